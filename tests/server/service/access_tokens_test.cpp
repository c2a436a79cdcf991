// Named bearer tokens: token files as people write them, the rules a set of tokens keeps, and
// which name an "authorization" value carries.
#include "server/service/access_tokens.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace sam::service {
namespace {

namespace fs = std::filesystem;

class TokenFile : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(path_); }

  std::string Write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_.string();
  }

  // The message ReadTokenFile throws for `text`.
  std::string Refusal(const std::string& text) {
    try {
      ReadTokenFile(Write(text));
    } catch (const std::runtime_error& error) {
      return error.what();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return "";
  }

  fs::path path_ = fs::temp_directory_path() / ("sam_tokens_" + std::to_string(::getpid()) + ".txt");
};

TEST_F(TokenFile, NamedTokensInFileOrderSkippingCommentsAndBlankLines) {
  const auto tokens = ReadTokenFile(Write("# who may call\n\nalice s3cret\n  bob\tother-secret  \n#carol x\n"));
  ASSERT_EQ(tokens.size(), 2u);
  EXPECT_EQ(tokens[0].name, "alice");
  EXPECT_EQ(tokens[0].token, "s3cret");
  EXPECT_EQ(tokens[1].name, "bob");
  EXPECT_EQ(tokens[1].token, "other-secret");
}

TEST_F(TokenFile, ABareTokenAloneIsNamedDefault) {
  const auto tokens = ReadTokenFile(Write("\n  just-a-token\n"));
  ASSERT_EQ(tokens.size(), 1u);
  EXPECT_EQ(tokens[0].name, "default");
  EXPECT_EQ(tokens[0].token, "just-a-token");
}

TEST_F(TokenFile, BadFilesAreRefusedNamingThePathAndWhatIsWrong) {
  const std::string path = path_.string();
  std::string message = Refusal("alice s3cret\nbob has three fields\n");
  EXPECT_NE(message.find("'" + path + "' line 2"), std::string::npos) << message;
  EXPECT_NE(message.find("got 4 fields"), std::string::npos) << message;
  message = Refusal("# only a comment\n\n");
  EXPECT_NE(message.find("'" + path + "' holds no token"), std::string::npos) << message;
  message = Refusal("bare-token\nalice s3cret\n");
  EXPECT_NE(message.find("a bare TOKEN line is allowed only as the file's one token"), std::string::npos) << message;
  message = Refusal("alice one\nalice two\n");
  EXPECT_NE(message.find("token name 'alice' is given twice"), std::string::npos) << message;
  message = Refusal("alice same\nbob same\n");
  EXPECT_NE(message.find("the token of 'bob' is also another name's token"), std::string::npos) << message;
  fs::remove(path_);
  try {
    ReadTokenFile(path);
    FAIL() << "a missing token file was read";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("cannot read token file '" + path + "'"), std::string::npos)
        << error.what();
  }
}

TEST(AccessTokens, EveryRuleIsCheckedNamingTheToken) {
  auto refusal = [](std::vector<NamedToken> tokens) {
    try {
      AccessTokens checked(std::move(tokens));
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refusal({{"", "x"}}), "token name '' must be non-empty and without whitespace");
  EXPECT_EQ(refusal({{"a b", "x"}}), "token name 'a b' must be non-empty and without whitespace");
  EXPECT_EQ(refusal({{"alice", ""}}), "the token of 'alice' must be non-empty and without whitespace");
  EXPECT_EQ(refusal({{"alice", "x\ty"}}), "the token of 'alice' must be non-empty and without whitespace");
  EXPECT_EQ(refusal({{"alice", "x"}, {"alice", "y"}}), "token name 'alice' is given twice");
  EXPECT_EQ(refusal({{"alice", "x"}, {"bob", "x"}}),
            "the token of 'bob' is also another name's token; give each its own");
  EXPECT_EQ(refusal({{"alice", "x"}, {"bob", "y"}}), "accepted");
}

TEST(AccessTokens, ABearerValueMatchesTheNameOfItsWholeToken) {
  const AccessTokens tokens({{"alice", "s3cret"}, {"bob", "s3cret-longer"}});
  EXPECT_FALSE(tokens.empty());
  EXPECT_EQ(tokens.size(), 2u);
  EXPECT_EQ(tokens.names(), (std::vector<std::string>{"alice", "bob"}));
  EXPECT_EQ(tokens.Match("Bearer s3cret"), "alice");
  EXPECT_EQ(tokens.Match("Bearer s3cret-longer"), "bob");
  EXPECT_EQ(tokens.Match("Bearer s3cre"), std::nullopt);    // a prefix
  EXPECT_EQ(tokens.Match("Bearer s3cret-"), std::nullopt);  // one byte more
  EXPECT_EQ(tokens.Match("Bearer S3CRET"), std::nullopt);
  EXPECT_EQ(tokens.Match("s3cret"), std::nullopt);         // no scheme
  EXPECT_EQ(tokens.Match("bearer s3cret"), std::nullopt);  // the scheme as written
  EXPECT_EQ(tokens.Match("Bearer "), std::nullopt);
  EXPECT_EQ(tokens.Match(""), std::nullopt);
}

TEST(AccessTokens, NoTokensIsAnOpenServiceThatMatchesNoOne) {
  const AccessTokens open;
  EXPECT_TRUE(open.empty());
  EXPECT_TRUE(open.names().empty());
  EXPECT_EQ(open.Match("Bearer anything"), std::nullopt);
}

}  // namespace
}  // namespace sam::service
