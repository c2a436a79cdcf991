// Who may call the Environment service: a set of named bearer tokens. A call carries
// "authorization: Bearer <token>"; the name of the token it matches owns the instances that
// call creates. With no tokens the service is open and every caller is the same anonymous owner.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sam::service {

struct NamedToken {
  std::string name;   // who holds it ("alice", "learner-1"): logged, never the secret itself
  std::string token;  // the secret
};

// A token file: one token per line, either "NAME TOKEN" or, as the only line, a bare "TOKEN"
// (named "default"); blank lines and lines starting with '#' are skipped. Throws
// std::runtime_error naming the path and the line when it cannot be read or parsed, or when
// the tokens break AccessTokens' rules.
std::vector<NamedToken> ReadTokenFile(const std::string& path);

class AccessTokens {
 public:
  AccessTokens() = default;
  // Throws std::invalid_argument for an empty name or token, a token with whitespace, or a
  // name or token given twice.
  explicit AccessTokens(std::vector<NamedToken> tokens);

  bool empty() const { return tokens_.empty(); }
  std::size_t size() const { return tokens_.size(); }
  // The names, in file order (for logs).
  std::vector<std::string> names() const;

  // The name of the token an "authorization" metadata value ("Bearer <token>") carries, or
  // nullopt. Every token is compared over its whole length, so the time taken does not say
  // which token, or how much of one, matched.
  std::optional<std::string> Match(std::string_view authorization) const;

 private:
  std::vector<NamedToken> tokens_;
};

}  // namespace sam::service
