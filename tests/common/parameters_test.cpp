// Parameter schemas (common/parameters.hpp) and registries (common/registry.hpp): defaults,
// broadcasting, every bound at its edge, the structured errors, the struct binding in both
// directions and the documentation table.

#include "safetwist/common/parameters.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "safetwist/common/registry.hpp"

namespace safetwist {
namespace {

using Shape = ParameterShape;
using Presence = ParameterPresence;

ParameterSchema exampleSchema() {
  return ParameterSchema({
      {.key = "c",
       .shape = Shape::kPerJoint,
       .presence = Presence::kDefault,
       .default_number = 50.0,
       .range = ParameterRange::positive(),
       .unit = "1/s",
       .text = "slope"},
      {.key = "k",
       .shape = Shape::kScalar,
       .range = ParameterRange::nonNegative(),
       .text = "gain |k|"},
      {.key = "limit",
       .shape = Shape::kPerJoint,
       .presence = Presence::kOptional,
       .range = ParameterRange::positive(),
       .text = "limit",
       .hint = "omit it"},
      {.key = "rate",
       .shape = Shape::kScalar,
       .presence = Presence::kDefault,
       .default_number = 1.0,
       .range = ParameterRange::leftOpen(0.0, 1.0),
       .text = "rate"},
      {.key = "cycles",
       .shape = Shape::kWholeNumber,
       .presence = Presence::kDefault,
       .default_number = 6.0,
       .range = ParameterRange::closed(0.0, 10.0),
       .text = "cycles"},
      {.key = "metric",
       .shape = Shape::kChoice,
       .presence = Presence::kDefault,
       .default_word = "torque",
       .choices = {"torque", "acceleration"},
       .text = "metric"},
  });
}

ParameterValues withK(double k) {
  ParameterValues v;
  v.setNumber("k", k);
  return v;
}

/// The ParameterError that complete() throws for `given`, as (key, index, message).
ParameterError errorOf(const ParameterValues& given, int n = 3) {
  try {
    exampleSchema().complete(given, n, "controller");
  } catch (const ParameterError& e) {
    return e;
  }
  ADD_FAILURE() << "complete() accepted the values";
  return ParameterError("", 0, "");
}

TEST(ParameterSchema, CompleteFillsDefaultsBroadcastsAndLeavesOptionalsAbsent) {
  const ParameterValues v = exampleSchema().complete(withK(2.0), 3, "controller");
  EXPECT_EQ(v.vector("c"), Vector::Constant(3, 50.0));  // a default is broadcast to n
  EXPECT_EQ(v.number("k"), 2.0);
  EXPECT_FALSE(v.has("limit"));
  EXPECT_TRUE(v.contains("limit"));
  EXPECT_EQ(v.number("rate"), 1.0);
  EXPECT_EQ(v.number("cycles"), 6.0);
  EXPECT_EQ(v.word("metric"), "torque");
  // In the schema's order, whatever the order given.
  ASSERT_EQ(v.entries().size(), 6u);
  EXPECT_EQ(v.entries()[0].first, "c");
  EXPECT_EQ(v.entries()[5].first, "metric");

  ParameterValues given = withK(0.0);
  given.setNumber("c", 7.0);  // one number for every joint
  EXPECT_EQ(exampleSchema().complete(given, 2, "").vector("c"), Vector::Constant(2, 7.0));
}

TEST(ParameterSchema, MissingAndUnknownKeysAreNamed) {
  ParameterError missing = errorOf({});
  EXPECT_EQ(missing.key(), "controller.k");
  EXPECT_EQ(missing.index(), 0);
  EXPECT_EQ(missing.message(), "required key is missing");
  EXPECT_STREQ(missing.what(), "controller.k: required key is missing");

  ParameterValues unknown = withK(1.0);
  unknown.setNumber("kk", 1.0);
  const ParameterError e = errorOf(unknown);
  EXPECT_EQ(e.key(), "controller.kk");
  EXPECT_EQ(e.message(), "unknown key");
  EXPECT_NE(e.hint().find("c, k, limit, rate, cycles, metric"), std::string::npos) << e.hint();
}

TEST(ParameterSchema, EveryBoundHoldsAtItsEdge) {
  const auto accepts = [](const std::string& key, double value) {
    ParameterValues v = withK(1.0);
    v.setNumber(key, value);
    try {
      exampleSchema().complete(v, 1, "s");
      return true;
    } catch (const ParameterError&) {
      return false;
    }
  };
  EXPECT_FALSE(accepts("c", 0.0));  // > 0
  EXPECT_TRUE(accepts("c", std::numeric_limits<double>::denorm_min()));
  EXPECT_TRUE(accepts("k", 0.0));  // >= 0
  EXPECT_FALSE(accepts("k", -std::numeric_limits<double>::denorm_min()));
  EXPECT_FALSE(accepts("rate", 0.0));  // (0, 1]
  EXPECT_TRUE(accepts("rate", 1.0));
  EXPECT_FALSE(accepts("rate", std::nextafter(1.0, 2.0)));
  EXPECT_TRUE(accepts("cycles", 0.0));  // whole, [0, 10]
  EXPECT_TRUE(accepts("cycles", 10.0));
  EXPECT_FALSE(accepts("cycles", 11.0));
  EXPECT_FALSE(accepts("cycles", 2.5));
  EXPECT_FALSE(accepts("k", std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(accepts("k", std::nan("")));
}

TEST(ParameterSchema, ErrorsNameTheEntryAndTheBound) {
  ParameterValues v = withK(1.0);
  v.setVector("c", (Vector(3) << 1.0, 0.0, 2.0).finished());
  ParameterError e = errorOf(v);
  EXPECT_EQ(e.key(), "controller.c");
  EXPECT_EQ(e.index(), 2);  // 1-based
  EXPECT_STREQ(e.what(), "controller.c[2]: expected > 0, got 0");

  v = withK(1.0);
  v.setVector("limit", Vector::Constant(3, -1.0));
  e = errorOf(v);
  EXPECT_STREQ(e.what(), "controller.limit[1]: expected > 0, got -1 (hint: omit it)");

  v = withK(1.0);
  v.setVector("c", Vector::Constant(2, 1.0));
  EXPECT_STREQ(errorOf(v).what(), "controller.c: expected 3 values (one per joint), got 2");

  v = withK(1.0);
  v.setNumber("rate", 0.0);
  EXPECT_STREQ(errorOf(v).what(), "controller.rate: expected in (0, 1], got 0");

  v = withK(1.0);
  v.setWord("metric", "speed");
  EXPECT_STREQ(errorOf(v).what(),
               "controller.metric: expected one of torque, acceleration, got 'speed'");
}

struct Settings {
  Vector c;
  double k = 0.0;
  std::optional<double> floor;
  enum class Metric { kTorque, kAcceleration } metric = Metric::kTorque;
  Vector phi = Vector::Zero(1);
};

const StructSchema<Settings>& settingsSchema() {
  static const StructSchema<Settings> s = [] {
    StructSchema<Settings> out;
    out.list(
        &Settings::c,
        {.key = "c", .shape = Shape::kPerJoint, .range = ParameterRange::positive(), .text = "c"});
    out.number(&Settings::k, {.key = "k",
                              .shape = Shape::kScalar,
                              .presence = Presence::kDefault,
                              .default_number = 5.0,
                              .text = "k"});
    out.optionalNumber(&Settings::floor, {.key = "floor",
                                          .shape = Shape::kScalar,
                                          .presence = Presence::kOptional,
                                          .text = "floor"});
    out.choice(
        &Settings::metric,
        {.key = "metric",
         .shape = Shape::kChoice,
         .presence = Presence::kDefault,
         .default_word = "torque",
         .choices = {"torque", "acceleration"},
         .text = "m"},
        std::vector<Settings::Metric>{Settings::Metric::kTorque, Settings::Metric::kAcceleration});
    out.list(&Settings::phi, {.key = "phi",
                              .shape = Shape::kPerJoint,
                              .presence = Presence::kDefault,
                              .default_number = 0.25,
                              .range = ParameterRange::nonNegative(),
                              .text = "phi"});
    return out;
  }();
  return s;
}

TEST(StructSchema, BuildAndValuesAreInverse) {
  ParameterValues given;
  given.setVector("c", (Vector(2) << 3.0, 4.0).finished());
  given.setNumber("floor", -1.5);
  given.setWord("metric", "acceleration");
  const ParameterValues complete = settingsSchema().schema().complete(given, 2, "x");
  const Settings s = settingsSchema().build(complete);
  EXPECT_EQ(s.c, (Vector(2) << 3.0, 4.0).finished());
  EXPECT_EQ(s.k, 5.0);
  ASSERT_TRUE(s.floor.has_value());
  EXPECT_EQ(*s.floor, -1.5);
  EXPECT_EQ(s.metric, Settings::Metric::kAcceleration);
  EXPECT_EQ(s.phi, Vector::Constant(2, 0.25));

  const ParameterValues back = settingsSchema().values(s, 2);
  ASSERT_EQ(back.entries().size(), complete.entries().size());
  for (std::size_t i = 0; i < back.entries().size(); ++i) {
    EXPECT_EQ(back.entries()[i].first, complete.entries()[i].first);
    EXPECT_EQ(back.entries()[i].second.present, complete.entries()[i].second.present);
    EXPECT_EQ(back.entries()[i].second.numbers, complete.entries()[i].second.numbers);
    EXPECT_EQ(back.entries()[i].second.word, complete.entries()[i].second.word);
  }

  Settings none = s;
  none.floor.reset();
  EXPECT_FALSE(settingsSchema().values(none, 2).has("floor"));
}

TEST(StructSchema, NormalizedBroadcastsAndChecks) {
  Settings s;
  s.c = Vector::Constant(1, 2.0);
  s.phi = Vector();  // empty: the default
  const Settings n = settingsSchema().normalized(s, 3, "controller");
  EXPECT_EQ(n.c, Vector::Constant(3, 2.0));
  EXPECT_EQ(n.phi, Vector::Constant(3, 0.25));
  s.c[0] = -1.0;
  try {
    settingsSchema().normalized(s, 3, "controller");
    FAIL() << "a negative c was accepted";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "controller.c");
  }
}

TEST(ParameterSchema, MarkdownTableHasARowPerKeyWithPipesEscaped) {
  const std::string table = exampleSchema().markdownTable();
  EXPECT_NE(table.find("| `c` | n values or one number, > 0 [1/s] | 50 | slope |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| `k` | a number, >= 0 | required | gain \\|k\\| |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| `limit` | n values or one number, > 0 | absent | limit |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| `metric` | one of torque, acceleration | torque | metric |"),
            std::string::npos)
      << table;
  EXPECT_EQ(ParameterSchema().markdownTable(), "This entry takes no parameters.\n");
}

TEST(ParameterSchema, ExampleValuesAreValidAndInsideTheBounds) {
  EXPECT_EQ(exampleSchema().example(2).number("k"), 1.0);  // 1 is allowed
  const ParameterSchema far(
      {{.key = "x", .shape = Shape::kJointList, .range = ParameterRange::closed(5.0, 9.0)},
       {.key = "y",
        .shape = Shape::kScalar,
        .range = {-std::numeric_limits<double>::infinity(), -3.0}},
       {.key = "m", .shape = Shape::kChoice, .choices = {"a", "b"}}});
  const ParameterValues v = far.example(2);
  EXPECT_EQ(v.vector("x"), Vector::Constant(2, 6.0));  // the bound + 1
  EXPECT_EQ(v.number("y"), -4.0);
  EXPECT_EQ(v.word("m"), "a");
}

TEST(ParameterSchema, AKeyDeclaredTwiceIsRefused) {
  EXPECT_THROW(ParameterSchema({{.key = "a"}, {.key = "a"}}), ConfigError);
}

struct Named {
  std::string name;
};

TEST(Registry, NamesAreUniqueAndUnknownNamesListTheKnown) {
  Registry<Named> r("widget");
  r.add({"a"}).add({"b"});
  EXPECT_THROW(r.add({"a"}), ConfigError);
  EXPECT_THROW(r.add({""}), ConfigError);
  EXPECT_EQ(r.names(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(r.find("b"), &r.entries()[1]);
  EXPECT_EQ(r.find("c"), nullptr);
  try {
    r.at("c");
    FAIL() << "an unknown name was found";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "unknown widget 'c' (known: a, b)");
  }
}

}  // namespace
}  // namespace safetwist
