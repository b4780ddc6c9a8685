#include "config/dvae_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/atomic_file.h"
#include "common/error.h"
#include "config/flat_json.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

TEST(FlatJson, ParsesNumbersStringsAndEscapes) {
  const auto o = ParseFlatJson(R"( {"a": -1.5e2, "b" : "x\"y\\z\n\u00e9", "c": 0} )", "f.json");
  ASSERT_EQ(o.size(), 3u);
  EXPECT_EQ(o[0].first, "a");
  EXPECT_DOUBLE_EQ(o[0].second.number, -150.0);
  EXPECT_TRUE(o[1].second.is_string);
  EXPECT_EQ(o[1].second.text, "x\"y\\z\n\xc3\xa9");
  EXPECT_FALSE(o[2].second.is_string);
  EXPECT_EQ(ParseFlatJson("{}", "f").size(), 0u);
}

TEST(FlatJson, WriteThenParseRoundTrips) {
  FlatJsonObject o(3);
  o[0] = {"s", {true, "tab\there \"q\"", 0}};
  o[1] = {"i", {false, "", 1024}};
  o[2] = {"d", {false, "", 1e-4}};
  const std::string text = WriteFlatJson(o);
  EXPECT_THAT(text, ::testing::HasSubstr("\"i\": 1024,"));
  const auto back = ParseFlatJson(text, "x");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0].second.text, "tab\there \"q\"");
  EXPECT_EQ(back[1].second.number, 1024);
  EXPECT_EQ(back[2].second.number, 1e-4);
}

TEST(FlatJson, MalformedInputNamesFileAndLine) {
  EXPECT_EQ(ErrorOf([] { ParseFlatJson("{\n\"a\": 1,\n\"b\" 2}", "c.json"); }),
            "c.json: malformed JSON at line 3: expected ':'");
  EXPECT_EQ(ErrorOf([] { ParseFlatJson("{\"a\": [1]}", "c.json"); }),
            "c.json: malformed JSON at line 1: value of 'a' must be a number or a string (flat "
            "objects only)");
  EXPECT_EQ(ErrorOf([] { ParseFlatJson("{\"a\": 1, \"a\": 2}", "c.json"); }),
            "c.json: malformed JSON at line 1: repeated key 'a'");
  EXPECT_EQ(ErrorOf([] { ParseFlatJson("{\"a\": 1} x", "c.json"); }),
            "c.json: malformed JSON at line 1: unexpected text after the closing '}'");
  EXPECT_EQ(ErrorOf([] { ParseFlatJson("{\"a\": \"open", "c.json"); }),
            "c.json: malformed JSON at line 1: unterminated string");
  EXPECT_EQ(ErrorOf([] { ParseFlatJson("", "c.json"); }),
            "c.json: malformed JSON at line 1: expected '{'");
}

TEST(DvaeConfig, NamedConfigsResolveToSourceTree) {
  const DvaeConfig paper = LoadDvaeConfig("paper");
  EXPECT_EQ(paper.name, "paper");
  EXPECT_EQ(paper.state_dim, 201);
  EXPECT_EQ(paper.latent_dim, 48);
  EXPECT_EQ(paper.lstm_hidden, 1024);
  EXPECT_EQ(paper.mlp_hidden, 1024);
  EXPECT_EQ(paper.window, 30);
  EXPECT_EQ(paper.batch_size, 64);
  EXPECT_EQ(paper.epochs, 200);
  EXPECT_DOUBLE_EQ(paper.learning_rate, 1e-4);

  const DvaeConfig cpu = LoadDvaeConfig("cpu");
  EXPECT_EQ(cpu.latent_dim, 48);
  EXPECT_EQ(cpu.lstm_hidden, 256);
  EXPECT_EQ(cpu.mlp_hidden, 256);
  EXPECT_FALSE(cpu.comment.empty());

  const DvaeConfig tiny = LoadDvaeConfig("tiny");
  EXPECT_EQ(tiny.latent_dim, 8);
  EXPECT_EQ(tiny.lstm_hidden, 32);
  EXPECT_EQ(tiny.mlp_hidden % 16, 0);
}

TEST(DvaeConfig, UnknownNameIsAnError) {
  const std::string msg = ErrorOf([] { LoadDvaeConfig("huge"); });
  EXPECT_THAT(msg, ::testing::StartsWith("huge: unknown config (known in "));
  EXPECT_THAT(msg, ::testing::HasSubstr("paper"));
  EXPECT_THAT(msg, ::testing::EndsWith("; or give a path to a .json file)"));
  EXPECT_EQ(ErrorOf([] { LoadDvaeConfig("/no/such/file.json"); }),
            ErrorOf([] { ReadFileToString("/no/such/file.json"); }));
}

TEST(DvaeConfig, SaveLoadRoundTripsThroughAPath) {
  DvaeConfig c;
  c.name = "mine";
  c.comment = "a \"quoted\" note";
  c.state_dim = 7;
  c.latent_dim = 3;
  c.lstm_hidden = 20;
  c.mlp_hidden = 48;
  c.window = 12;
  c.batch_size = 5;
  c.epochs = 9;
  c.learning_rate = 3.5e-4;
  const std::string path = testing::TempDir() + "/mine.json";
  SaveDvaeConfig(path, c);
  const DvaeConfig d = LoadDvaeConfig(path);
  EXPECT_EQ(d.name, c.name);
  EXPECT_EQ(d.comment, c.comment);
  EXPECT_EQ(d.state_dim, 7);
  EXPECT_EQ(d.latent_dim, 3);
  EXPECT_EQ(d.lstm_hidden, 20);
  EXPECT_EQ(d.mlp_hidden, 48);
  EXPECT_EQ(d.window, 12);
  EXPECT_EQ(d.batch_size, 5);
  EXPECT_EQ(d.epochs, 9);
  EXPECT_EQ(d.learning_rate, 3.5e-4);
}

TEST(DvaeConfig, MissingKeysKeepDefaults) {
  const DvaeConfig c = DvaeConfigFromJson("{\"latent_dim\": 16}", "c.json");
  EXPECT_EQ(c.latent_dim, 16);
  EXPECT_EQ(c.lstm_hidden, 1024);
  EXPECT_EQ(c.state_dim, 201);
}

TEST(DvaeConfig, BadValuesAreErrors) {
  EXPECT_EQ(ErrorOf([] { DvaeConfigFromJson("{\"mlp_hidden\": 100}", "c.json"); }),
            "c.json: mlp_hidden must be divisible by 16 (GroupNorm groups), got 100");
  EXPECT_EQ(ErrorOf([] { DvaeConfigFromJson("{\"latent_dims\": 4}", "c.json"); }),
            "c.json: unknown key 'latent_dims'");
  EXPECT_EQ(ErrorOf([] { DvaeConfigFromJson("{\"window\": 2.5}", "c.json"); }),
            "c.json: 'window' must be an integer");
  EXPECT_EQ(ErrorOf([] { DvaeConfigFromJson("{\"name\": 3}", "c.json"); }),
            "c.json: 'name' must be a string");
  EXPECT_EQ(ErrorOf([] { DvaeConfigFromJson("{\"lstm_hidden\": 0}", "c.json"); }),
            "c.json: lstm_hidden must be positive, got 0");
  EXPECT_EQ(ErrorOf([] { DvaeConfigFromJson("{\"learning_rate\": \"fast\"}", "c.json"); }),
            "c.json: 'learning_rate' must be a number");
  EXPECT_EQ(ErrorOf([] { DvaeConfigFromJson("{\"decoder_output\": \"delta\"}", "c.json"); }),
            "c.json: decoder_output must be \"absolute\", \"offset\" or \"velocity\", got \"delta\"");
}

TEST(DvaeConfig, DecoderOutputDefaultsToTheSeedsAndRoundTrips) {
  EXPECT_EQ(DvaeConfigFromJson("{}", "c.json").decoder_output, "absolute");
  EXPECT_EQ(LoadDvaeConfig("paper").decoder_output, "absolute");
  DvaeConfig c;
  c.decoder_output = "offset";
  const DvaeConfig back = DvaeConfigFromJson(DvaeConfigToJson(c), "c.json");
  EXPECT_EQ(back.decoder_output, "offset");
  EXPECT_TRUE(back.offset_output());
}

}  // namespace
}  // namespace mdvae
