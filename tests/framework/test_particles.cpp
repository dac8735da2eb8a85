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

TEST(Particles, GroupsByName) {
  Particles p(2);
  EXPECT_EQ(p.group_index("specimen"), 0);
  EXPECT_EQ(p.group_index("grip"), 1);
  EXPECT_EQ(p.group_index("specimen"), 0);
  EXPECT_EQ(p.find_group("grip"), 1);
  EXPECT_EQ(p.find_group("tool"), -1);
}
