#include "segmentation/region.h"

#include <gtest/gtest.h>

namespace coilsim::segmentation {
namespace {

// Two bright boxes (values 200 and 180) on a background of 10, 20 x 10 x 10 voxels.
Volume TwoBoxes() {
  Volume v;
  v.size = Eigen::Vector3i(20, 10, 10);
  v.spacing_m = Eigen::Vector3d::Constant(0.5e-3);
  v.origin_m = Eigen::Vector3d(1e-3, 2e-3, 3e-3);
  v.values.assign(v.VoxelCount(), 10.0f);
  for (int k = 2; k < 8; ++k)
    for (int j = 2; j < 8; ++j) {
      for (int i = 1; i < 6; ++i) v.values[v.Linear(i, j, k)] = 200.0f;    // 5 x 6 x 6 = 180 voxels
      for (int i = 9; i < 19; ++i) v.values[v.Linear(i, j, k)] = 180.0f;   // 10 x 6 x 6 = 360 voxels
    }
  return v;
}

TEST(Region, OtsuSplitsTwoLevels) {
  const Volume v = TwoBoxes();
  const double t = OtsuThreshold(v);
  EXPECT_GT(t, 10.0);
  EXPECT_LE(t, 180.0);
}

TEST(Region, LargestOrSeededComponent) {
  const Volume v = TwoBoxes();
  std::vector<std::uint8_t> mask;
  RegionStats stats;
  std::string error;
  ASSERT_TRUE(SelectRegion(v, 100.0, std::nullopt, &mask, &stats, &error)) << error;
  EXPECT_EQ(stats.component_count, 2);
  EXPECT_EQ(stats.region_count, 360);
  EXPECT_EQ(mask[v.Linear(10, 5, 5)], 1);
  EXPECT_EQ(mask[v.Linear(3, 5, 5)], 0);
  // A seed in the small box (world position of voxel (3, 5, 5)), slightly off-centre.
  const Eigen::Vector3d seed = v.IndexToWorld(Eigen::Vector3d(3.3, 5, 5));
  ASSERT_TRUE(SelectRegion(v, 100.0, seed, &mask, &stats, &error)) << error;
  EXPECT_EQ(stats.region_count, 180);
  EXPECT_EQ(stats.seed_voxel, Eigen::Vector3i(3, 5, 5));
  // Otsu when no threshold is given.
  ASSERT_TRUE(SelectRegion(v, std::nullopt, seed, &mask, &stats, &error)) << error;
  EXPECT_TRUE(stats.threshold_from_otsu);
  EXPECT_EQ(stats.region_count, 180);
  // A seed far from any bright voxel, a threshold nothing reaches.
  EXPECT_FALSE(SelectRegion(v, 100.0, v.IndexToWorld(Eigen::Vector3d(0, 0, 0)), &mask, &stats, &error));
  EXPECT_NE(error.find("seed"), std::string::npos) << error;
  EXPECT_FALSE(SelectRegion(v, 300.0, std::nullopt, &mask, &stats, &error));
}

TEST(Region, CropKeepsWorldPositions) {
  const Volume v = TwoBoxes();
  Volume c;
  std::string error;
  ASSERT_TRUE(Crop(v, {Eigen::Vector3i(8, 1, 1), Eigen::Vector3i(30, 8, 8)}, &c, &error)) << error;
  EXPECT_EQ(c.size, Eigen::Vector3i(12, 8, 8));
  EXPECT_LT((c.IndexToWorld(Eigen::Vector3d(1, 2, 3)) - v.IndexToWorld(Eigen::Vector3d(9, 3, 4))).norm(), 1e-15);
  EXPECT_EQ(c.At(1, 2, 3), v.At(9, 3, 4));
  EXPECT_FALSE(Crop(v, {Eigen::Vector3i(25, 0, 0), Eigen::Vector3i(30, 5, 5)}, &c, &error));
}

}  // namespace
}  // namespace coilsim::segmentation
