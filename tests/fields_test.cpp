#include "problems/fields.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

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
  EXPECT_EQ(docs[0], (FieldDoc{"low", 1.0, "[0.5, 10]", "m", "the floor", ""}));
  EXPECT_EQ(docs[1].range, "[`low`, 10], the default lifted into it");
  EXPECT_EQ(docs[2].range, "[0, 1)");
  EXPECT_EQ(docs[3].range, ">= 0, >= `low`");
  EXPECT_EQ(docs[4].range, "integer in [0, 10]");
  EXPECT_EQ(docs[6].range, "`\"slow\"` or `\"fast\"`");
  EXPECT_EQ(docs[6].default_value, "fast");
}

// A struct whose sections nest, read by accessors, with a derived default,
// a section and a list of entries, as the config's tables are.
struct Entry {
  double at = 0;
};
struct Nested {
  double span = 0;
  struct {
    double step = 0;
    std::string name;
  } inner;
  std::vector<Entry> entries;
};

const FieldTable<Nested>& nestedFields() {
  static const FieldTable<Entry> entry =
      FieldTable<Entry>().number("at", &Entry::at, 0, atLeast(0), "s", "when");
  static const auto table =
      FieldTable<Nested>()
          .number("span", MPC_FIELD(span), 4, positiveUpTo(10), "s", "how long")
          .section("inner",
                   FieldTable<Nested>()
                       .number("step", MPC_FIELD(inner.step),
                               {"`span` / 2", [](const Nested& n) { return n.span / 2; }},
                               atLeast(0), "s", "a step")
                       .text("name", MPC_FIELD(inner.name), std::string("x"), "a name"),
                   [](Params& p, Nested& n) {
                     if (n.inner.step > n.span) throw std::invalid_argument(p.keyPath("step"));
                   })
          .list({"entries", nlohmann::json::array(), "", "", "a list", ""}, entry,
                [](Params& p, Nested& n) {
                  const nlohmann::json& list = p.raw("entries");
                  for (size_t i = 0; i < list.size(); ++i)
                    n.entries.push_back(entry.read(list[i], p.keyPath("entries") + "[" +
                                                                std::to_string(i) + "]"));
                },
                [](const Nested& n, nlohmann::json& j) {
                  j["entries"] = nlohmann::json::array();
                  for (const Entry& e : n.entries) j["entries"].push_back(entry.write(e));
                });
  return table;
}

std::string nestedError(const nlohmann::json& j) {
  try {
    nestedFields().read(j, "n");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Fields, SectionsListsAndDerivedDefaultsReadWriteAndDocument) {
  const Nested n = nestedFields().read({{"span", 6}, {"entries", {{{"at", 1}}}}}, "n");
  EXPECT_EQ(n.inner.step, 3);  // derived from the span read before it
  EXPECT_EQ(n.inner.name, "x");
  ASSERT_EQ(n.entries.size(), 1u);
  EXPECT_EQ(n.entries[0].at, 1);
  const nlohmann::json written = nestedFields().write(n);
  EXPECT_EQ(written, (nlohmann::json{{"span", 6.0},
                                     {"inner", {{"step", 3.0}, {"name", "x"}}},
                                     {"entries", {{{"at", 1.0}}}}}));
  EXPECT_EQ(nestedFields().write(nestedFields().read(written, "n")), written);

  EXPECT_EQ(nestedError({{"span", 0}}), "n.span: must be in (0, 10] (got 0)");
  EXPECT_EQ(nestedError({{"inner", {{"stp", 1}}}}), "n.inner.stp: unknown key");
  EXPECT_EQ(nestedError({{"inner", {{"step", 5}}}}), "n.inner.step");  // the section's check
  EXPECT_EQ(nestedError({{"entries", {{{"at", -1}}}}}), "n.entries[0].at: must be in [0, inf] (got -1)");

  std::vector<std::string> keys;
  for (const FieldDoc& d : nestedFields().docs()) keys.push_back(d.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"span", "inner.step", "inner.name", "entries",
                                            "entries[i].at"}));
  const std::vector<FieldDoc> docs = nestedFields().docs();
  EXPECT_EQ(docs[0].range, "(0, 10]");
  EXPECT_TRUE(docs[1].default_value.is_null());
  EXPECT_EQ(docs[1].default_text, "`span` / 2");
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
