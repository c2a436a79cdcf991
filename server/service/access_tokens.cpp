#include "server/service/access_tokens.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sam::service {

namespace {

bool HasWhitespace(std::string_view text) {
  return std::any_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c) != 0; });
}

// Compares every byte of `expected`, whatever `given` is, so the time does not depend on the
// length of a matching prefix.
bool ConstantTimeEquals(std::string_view given, std::string_view expected) {
  unsigned char difference = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    difference |= static_cast<unsigned char>(expected[i] ^ (i < given.size() ? given[i] : 0));
  }
  return difference == 0;
}

}  // namespace

AccessTokens::AccessTokens(std::vector<NamedToken> tokens) : tokens_(std::move(tokens)) {
  std::set<std::string> names;
  std::set<std::string> secrets;
  for (const NamedToken& entry : tokens_) {
    if (entry.name.empty() || HasWhitespace(entry.name)) {
      throw std::invalid_argument("token name '" + entry.name + "' must be non-empty and without whitespace");
    }
    if (entry.token.empty() || HasWhitespace(entry.token)) {
      throw std::invalid_argument("the token of '" + entry.name + "' must be non-empty and without whitespace");
    }
    if (!names.insert(entry.name).second) throw std::invalid_argument("token name '" + entry.name + "' is given twice");
    if (!secrets.insert(entry.token).second) {
      throw std::invalid_argument("the token of '" + entry.name + "' is also another name's token; give each its own");
    }
  }
}

std::vector<NamedToken> ReadTokenFile(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read token file '" + path + "'");
  std::vector<NamedToken> tokens;
  bool has_bare_token = false;
  std::string line;
  int line_number = 0;
  while (std::getline(file, line)) {
    ++line_number;
    std::istringstream fields(line);
    std::vector<std::string> words;
    for (std::string word; fields >> word;) words.push_back(word);
    if (words.empty() || words[0][0] == '#') continue;
    if (words.size() == 1) {
      has_bare_token = true;
      tokens.push_back({"default", words[0]});
    } else if (words.size() == 2) {
      tokens.push_back({words[0], words[1]});
    } else {
      throw std::runtime_error("token file '" + path + "' line " + std::to_string(line_number) +
                               ": expected 'NAME TOKEN' or a bare TOKEN, got " + std::to_string(words.size()) +
                               " fields");
    }
  }
  if (file.bad()) throw std::runtime_error("cannot read token file '" + path + "'");
  if (tokens.empty()) throw std::runtime_error("token file '" + path + "' holds no token");
  if (has_bare_token && tokens.size() > 1) {
    throw std::runtime_error("token file '" + path +
                             "': a bare TOKEN line is allowed only as the file's one token; name every token ('NAME "
                             "TOKEN') when there are several");
  }
  try {
    AccessTokens checked(tokens);
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error("token file '" + path + "': " + error.what());
  }
  return tokens;
}

std::vector<std::string> AccessTokens::names() const {
  std::vector<std::string> result;
  for (const NamedToken& entry : tokens_) result.push_back(entry.name);
  return result;
}

std::optional<std::string> AccessTokens::Match(std::string_view authorization) const {
  constexpr std::string_view kScheme = "Bearer ";
  const bool has_scheme = authorization.substr(0, kScheme.size()) == kScheme;
  const std::string_view given = has_scheme ? authorization.substr(kScheme.size()) : std::string_view();
  std::optional<std::string> matched;
  for (const NamedToken& entry : tokens_) {  // no early exit: every token is compared
    if (ConstantTimeEquals(given, entry.token) && has_scheme) matched = entry.name;
  }
  return matched;
}

}  // namespace sam::service
