#include "problems/fields.h"

#include <gtest/gtest.h>

namespace mpc {
namespace {

enum class Mode { Slow, Fast };
struct Toy {
  double low, high, rate, cap;
  int count;
  bool flag;
  Mode mode;
};

const FieldTable<Toy>& toyFields() {
  static const auto table =
      FieldTable<Toy>()
          .number("low", &Toy::low, 1, in(0.5, 10), "m", "the floor")
          .number("high", &Toy::high, 2, between("low", 10), "m", "lifted above low")
          .number("rate", &Toy::rate, 0.5, below(0, 1), "", "a decay")
          .number("cap", &Toy::cap, 5, atLeast(0).notBelow("low"), "", "at least low")
          .integer("count", &Toy::count, 3, 0, 10, "", "a count")
          .boolean("flag", &Toy::flag, false, "a flag")
          .choice("mode", &Toy::mode, Mode::Fast, {{"slow", Mode::Slow}, {"fast", Mode::Fast}},
                  "a mode");
  return table;
}

std::string error(const nlohmann::json& j) {
  try {
    toyFields().read(j, "toy");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Fields, ReadsDefaultsAndWritesThemBack) {
  const Toy toy = toyFields().defaults();
  EXPECT_EQ(toy.high, 2);
  EXPECT_EQ(toy.mode, Mode::Fast);
  const nlohmann::json written = toyFields().write(toy);
  EXPECT_EQ(written, (nlohmann::json{{"low", 1.0}, {"high", 2.0}, {"rate", 0.5}, {"cap", 5.0},
                                     {"count", 3}, {"flag", false}, {"mode", "fast"}}));
  EXPECT_TRUE(written["count"].is_number_integer());
  EXPECT_TRUE(written["low"].is_number_float());
  EXPECT_EQ(toyFields().write(toyFields().read(written, "toy")), written);
}

TEST(Fields, ErrorsNameTheKeyPath) {
  EXPECT_EQ(error({{"low", 0.1}}), "toy.low: must be in [0.5, 10] (got 0.1)");
  EXPECT_EQ(error({{"rate", 1}}), "toy.rate: must be in [0, 1] (got 1)");  // 1 - 1e-12 shown
  EXPECT_EQ(error({{"count", 2.5}}), "toy.count: must be an integer (got 2.5)");
  EXPECT_EQ(error({{"flag", 1}}), "toy.flag: must be true or false (got 1)");
  EXPECT_EQ(error({{"mode", "medium"}}), "toy.mode: must be \"slow\" or \"fast\" (got \"medium\")");
  EXPECT_EQ(error({{"low", 6}, {"cap", 5}}), "toy.cap: must be >= low");
  EXPECT_EQ(error({{"hihg", 1}}), "toy.hihg: unknown key");
}

TEST(Fields, ABoundFromAnotherKeyLiftsTheDefault) {
  EXPECT_EQ(toyFields().read({{"low", 3}}, "toy").high, 3);
  EXPECT_EQ(error({{"low", 3}, {"high", 2}}), "toy.high: must be in [3, 10] (got 2)");
}

TEST(Fields, DocsShowEachRow) {
  const std::vector<FieldDoc> docs = toyFields().docs();
  ASSERT_EQ(docs.size(), 7u);
  EXPECT_EQ(docs[0], (FieldDoc{"low", 1.0, "[0.5, 10]", "m", "the floor"}));
  EXPECT_EQ(docs[1].range, "[`low`, 10], the default lifted into it");
  EXPECT_EQ(docs[2].range, "[0, 1)");
  EXPECT_EQ(docs[3].range, ">= 0, >= `low`");
  EXPECT_EQ(docs[4].range, "integer in [0, 10]");
  EXPECT_EQ(docs[6].range, "`\"slow\"` or `\"fast\"`");
  EXPECT_EQ(docs[6].default_value, "fast");
}

TEST(Fields, NumbersShowAsOneWritesThem) {
  EXPECT_EQ(showNumber(1e-8), "1e-8");
  EXPECT_EQ(showNumber(1e9), "1e9");
  EXPECT_EQ(showNumber(100), "100");
  EXPECT_EQ(showNumber(0.25), "0.25");
  EXPECT_EQ(showNumber(1e-4), "1e-4");
  EXPECT_EQ(showNumber(1.0 / 512), "0.001953125");
  EXPECT_EQ(showNumber(1.1), "1.1");
}

}  // namespace
}  // namespace mpc
