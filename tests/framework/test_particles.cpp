#include <adaptsph/particles.hpp>

#include <gtest/gtest.h>

using namespace adaptsph;

TEST(Particles, CoreFieldsOnlyUntilModulesAskForMore) {
  Particles p(2);
  EXPECT_EQ(p.field_names(), (std::vector<std::string>{"h", "mass", "position", "velocity"}));
  EXPECT_FALSE(p.has_field("plastic_strain"));
  p.add_field(*find_standard_field("plastic_strain"));
  EXPECT_TRUE(p.has_field("plastic_strain"));
  EXPECT_EQ(p.field("position").components, 2);
  EXPECT_EQ(p.field("plastic_strain").components, 1);
  Particles q(3);
  q.add_field(*find_standard_field("stress"));
  EXPECT_EQ(q.field("stress").components, 9);
}

TEST(Particles, AppendGivesFreshIdsAndRemoveCompactsInOrder) {
  Particles p(3);
  p.append(5);
  p.append(3);
  ASSERT_EQ(p.size(), 8u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.id[i], static_cast<std::int64_t>(i));
    EXPECT_EQ(p.origin[i], p.id[i]);
    p.field("mass").data[i] = 10.0 + i;
    p.field("position").at(i)[2] = -1.0 * i;
  }
  std::vector<char> drop = {0, 1, 0, 0, 1, 1, 0, 0};
  p.remove(drop);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p.id, (std::vector<std::int64_t>{0, 2, 3, 6, 7}));
  std::vector<double> mass = p.field("mass").data;
  EXPECT_EQ(mass, (std::vector<double>{10, 12, 13, 16, 17}));
  EXPECT_EQ(p.field("position").at(3)[2], -6.0);
  // New particles never reuse a removed id.
  std::size_t first = p.append(1);
  EXPECT_EQ(p.id[first], 8);
}

TEST(Particles, RevisionChangesWithAppendAndRemoveAndIsOwnToEachCopy) {
  Particles p(2), other(2);
  EXPECT_NE(p.revision(), other.revision());
  std::uint64_t r = p.revision();
  p.append(2);
  EXPECT_NE(p.revision(), r);
  r = p.revision();
  p.remove({1, 0});
  EXPECT_NE(p.revision(), r);
  // Copies and moves, both ways, never share a revision with the object they came from.
  Particles copy = p;
  EXPECT_NE(copy.revision(), p.revision());
  r = p.revision();
  Particles moved = std::move(p);
  EXPECT_NE(moved.revision(), r);
  EXPECT_NE(p.revision(), r);
  r = other.revision();
  other = copy;
  EXPECT_NE(other.revision(), r);
  EXPECT_NE(other.revision(), copy.revision());
  other = std::move(copy);
  EXPECT_NE(other.revision(), copy.revision());
  EXPECT_EQ(other.size(), 1u);
}

TEST(Particles, GroupsByName) {
  Particles p(2);
  EXPECT_EQ(p.group_index("specimen"), 0);
  EXPECT_EQ(p.group_index("grip"), 1);
  EXPECT_EQ(p.group_index("specimen"), 0);
  EXPECT_EQ(p.find_group("grip"), 1);
  EXPECT_EQ(p.find_group("tool"), -1);
}

// Fields and components by name, as outputs and criteria name them.
TEST(Particles, FieldComponentsByName) {
  Particles p(3);
  p.add_field(*find_standard_field("stress"));
  p.add_field(*find_standard_field("von_mises"));
  EXPECT_EQ(component_field("velocity_x", 3), "velocity");
  EXPECT_EQ(component_field("stress_xy", 3), "stress");
  EXPECT_EQ(component_field("von_mises", 3), "von_mises");  // "_mises" is not an axis suffix
  EXPECT_EQ(component_field("velocity_z", 2), "velocity_z");  // no z axis in 2D
  auto is = [](FieldComponent c, const std::string& f, int k) { return c.field == f && c.component == k; };
  EXPECT_TRUE(is(find_component(p, "von_mises"), "von_mises", 0));
  EXPECT_TRUE(is(find_component(p, "velocity_z"), "velocity", 2));
  EXPECT_TRUE(is(find_component(p, "stress_yz"), "stress", 1 * 3 + 2));
  EXPECT_THROW(find_component(p, "velocity"), std::invalid_argument);     // several components
  EXPECT_THROW(find_component(p, "velocity_xy"), std::invalid_argument);  // a vector has one axis
  EXPECT_THROW(find_component(p, "strain_x"), std::invalid_argument);     // no such field
  Particles q(2);
  EXPECT_THROW(find_component(q, "velocity_z"), std::invalid_argument);
}
