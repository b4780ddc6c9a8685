#include "prior/motion_dataset.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/atomic_file.h"
#include "motion/motion_state.h"
#include "motion/motion_test_helpers.h"
#include "motion/windows.h"
#include "smpl/body_model.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

// A dataset folder with takes a (45 frames, train), b (40, train), c (35, val) and an
// extra manifest column, plus a tiny body model.
struct TinyDataset {
  std::string dir, body;
  MotionSequence a, b, c;
  TinyDataset() {
    dir = testing::TempDir();
    body = dir + "/body.npz";
    WriteBodyModelData(body, testing::TinyBodyModelData());
    a = testing::RandomSequence(45, 30.0, 6, 1);
    b = testing::RandomSequence(40, 30.0, 6, 2);
    c = testing::RandomSequence(35, 30.0, 6, 3);
    WriteAmass(dir + "/a.npz", a);
    WriteAmass(dir + "/b.npz", b);
    WriteAmass(dir + "/c.npz", c);
    WriteFileAtomically(dir + "/manifest.csv",
                        "take,source,frames,fps,mean_residual_mm,max_residual_mm,split,note\n"
                        "a,x/a.bvh,45,30,1.0,2.0,train,hi\n"
                        "b,x/b.bvh,40,30,1.0,2.0,train,\n"
                        "c,x/c.bvh,35,30,1.0,2.0,val,\n");
  }
  MotionDatasetOptions Options(const std::string& split = "train") const {
    MotionDatasetOptions o;
    o.split = split;
    o.body_path = body;
    return o;
  }
};

TEST(MotionDatasetTest, CutsCanonicalWindowsOfEveryTakeOfTheSplit) {
  TinyDataset d;
  const MotionDataset ds = LoadMotionDataset(d.dir, d.Options());
  // a: starts 0, 10 (a third at 20 would need 51 frames); b: start 0.
  ASSERT_EQ(ds.size(), 3);
  EXPECT_EQ(ds.windows.sizes(), (std::vector<int64_t>{3, 31, StateLayout::kDim}));
  EXPECT_EQ(ds.windows.scalar_type(), torch::kFloat32);
  EXPECT_EQ(ds.takes, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(ds.take_index, (std::vector<int64_t>{0, 0, 1}));
  EXPECT_EQ(ds.starts, (std::vector<int64_t>{0, 10, 0}));
  EXPECT_EQ(ds.take_sources, (std::vector<std::string>{"x/a.bvh", "x/b.bvh"}));
  EXPECT_FALSE(ds.from_cache);

  // Same as cutting the states by hand (the file round trip is float64 -> float64).
  const BodyModel body = BodyModel::Load(d.body);
  const MotionSequence a = ReadAmass(d.dir + "/a.npz");
  const StateWindows w = MakeStateWindows(StateFromSequence(a, body));
  EXPECT_TRUE(torch::equal(ds.windows[1], w.x[1].to(torch::kFloat32)));
  // Canonical: each window's first pelvis at x = y = 0.
  const auto pelvis0 = StateLayout::kJoints.Of(ds.windows.select(1, 0)).narrow(-1, 0, 2);
  EXPECT_LT(pelvis0.abs().max().item<double>(), 1e-3);
}

TEST(MotionDatasetTest, ReusesTheCacheUntilTheOptionsChange) {
  TinyDataset d;
  const MotionDataset first = LoadMotionDataset(d.dir, d.Options());
  EXPECT_TRUE(std::filesystem::exists(WindowCachePath(d.dir, "train")));
  const MotionDataset again = LoadMotionDataset(d.dir, d.Options());
  EXPECT_TRUE(again.from_cache);
  EXPECT_TRUE(torch::equal(first.windows, again.windows));
  EXPECT_EQ(again.take_sources, first.take_sources);  // from the manifest, cached or not
  EXPECT_EQ(again.starts, first.starts);

  MotionDatasetOptions o = d.Options();
  o.stride = 5;  // a: 0, 5, 10; b: 0, 5
  const MotionDataset strided = LoadMotionDataset(d.dir, o);
  EXPECT_FALSE(strided.from_cache);
  EXPECT_EQ(strided.size(), 5);

  o.max_windows = 2;
  const MotionDataset capped = LoadMotionDataset(d.dir, o);
  EXPECT_TRUE(capped.from_cache);
  EXPECT_EQ(capped.size(), 2);
  EXPECT_EQ(capped.starts.size(), 2u);
  // Evenly spaced: windows 0 and 2 of the five (a at 0, a at 10).
  EXPECT_TRUE(torch::equal(capped.windows[0], strided.windows[0]));
  EXPECT_TRUE(torch::equal(capped.windows[1], strided.windows[2]));
  EXPECT_EQ(capped.starts, (std::vector<int64_t>{strided.starts[0], strided.starts[2]}));

  const MotionDataset val = LoadMotionDataset(d.dir, d.Options("val"));
  EXPECT_EQ(val.size(), 1);
  EXPECT_EQ(val.takes, (std::vector<std::string>{"c"}));
}

TEST(MotionDatasetTest, ErrorsNameTheFile) {
  TinyDataset d;
  const std::string empty = testing::TempDir();
  EXPECT_EQ(ErrorOf([&] { LoadMotionDataset(empty, d.Options()); }),
            empty + "/manifest.csv: manifest not found (run `mdvae build-dataset` first)");
  EXPECT_EQ(ErrorOf([&] { LoadMotionDataset(d.dir, d.Options("test")); }),
            d.dir + "/manifest.csv: no takes in split 'test'");
  std::filesystem::remove(d.dir + "/b.npz");
  EXPECT_EQ(ErrorOf([&] { LoadMotionDataset(d.dir, d.Options()); }),
            d.dir + "/b.npz: take listed in " + d.dir + "/manifest.csv not found");

  WriteFileAtomically(empty + "/manifest.csv", "take,frames,split\na,3,train\n");
  EXPECT_EQ(ErrorOf([&] { ReadManifest(empty + "/manifest.csv"); }),
            empty + "/manifest.csv: missing column 'fps'");
  WriteFileAtomically(empty + "/manifest.csv", "take,frames,fps,split\na,x,30,train\n");
  EXPECT_EQ(ErrorOf([&] { ReadManifest(empty + "/manifest.csv"); }),
            empty + "/manifest.csv: line 2: frames/fps are not numbers");
}

TEST(MotionDatasetTest, TooShortSplitIsAnError) {
  TinyDataset d;
  MotionDatasetOptions o = d.Options("val");
  o.window = 40;  // c has 35 frames
  EXPECT_EQ(ErrorOf([&] { LoadMotionDataset(d.dir, o); }),
            d.dir + "/manifest.csv: split 'val' has no take of at least 41 frames");
}

TEST(MotionDatasetTest, TimeWarpingAddsEachTakePlayedAtEverySpeed) {
  TinyDataset d;
  MotionDatasetOptions o = d.Options();
  o.window = 10;
  o.stride = 5;
  o.speeds = {1.0, 2.0};
  const MotionDataset ds = LoadMotionDataset(d.dir, o);
  // a (45 frames): 7 windows as captured, 23 frames at speed 2 -> starts 0, 5, 10; b (40):
  // 6 windows, 20 frames at speed 2 -> starts 0, 5.
  ASSERT_EQ(ds.size(), 18);
  EXPECT_EQ(ds.take_index, (std::vector<int64_t>{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(ds.speed[6], 1.0);
  EXPECT_EQ(ds.speed[7], 2.0);
  EXPECT_EQ(ds.starts[9], 10);
  EXPECT_EQ(ds.starts[17], 5);
  // Played twice as fast, the window from frame 0 holds every other captured frame, in the
  // same canonical frame (that of frame 0).
  for (int64_t k = 0; k <= 5; ++k) {
    EXPECT_TRUE(torch::allclose(ds.windows[7][k], ds.windows[0][2 * k], 1e-5, 1e-5)) << "frame " << k;
  }
  EXPECT_FALSE(torch::allclose(ds.windows[7][1], ds.windows[0][1], 1e-3, 1e-3));

  // Its own cache, next to the plain one, and read back whole.
  EXPECT_TRUE(std::filesystem::exists(WindowCachePath(d.dir, "train", o.speeds)));
  EXPECT_EQ(WindowCachePath(d.dir, "train", o.speeds), d.dir + "/windows_train_speeds_1_2.npz");
  EXPECT_FALSE(std::filesystem::exists(WindowCachePath(d.dir, "train")));
  const MotionDataset again = LoadMotionDataset(d.dir, o);
  EXPECT_TRUE(again.from_cache);
  EXPECT_TRUE(torch::equal(again.windows, ds.windows));
  EXPECT_EQ(again.speed, ds.speed);

  o.speeds = {2.5};
  EXPECT_EQ(ErrorOf([&] { LoadMotionDataset(d.dir, o); }), "speeds: each must be in [0.5, 2], got 2.5");
  o.speeds = {};
  EXPECT_EQ(ErrorOf([&] { LoadMotionDataset(d.dir, o); }), "speeds: no playback speed given");
}

}  // namespace
}  // namespace mdvae
