// FTZ/DAZ is on in every task of parallel_for_ftz_daz, on whichever thread, and off elsewhere.
#include "reference/ftz_daz.hpp"
#include "reference/reference_casters.hpp"
#include "renderer/scene/test_scenes.hpp"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <thread>

namespace oqbench {
namespace {

// Enough work per task that the workers take part.
void spin() {
  volatile double x = 0;
  for (int k = 0; k < 2000; ++k) x = x + 1.0;
}

TEST(FtzDaz, ScopeSetsAndRestores) {
  ASSERT_FALSE(ftz_daz_enabled());
  {
    FtzDazScope scope;
    EXPECT_TRUE(ftz_daz_enabled());
    volatile float tiny = 1e-39f;  // a denormal input reads as zero under DAZ
    EXPECT_EQ(tiny * 1.f, 0.f);
  }
  EXPECT_FALSE(ftz_daz_enabled());
}

TEST(FtzDaz, EveryTaskAndNoneOutside) {
  std::atomic<int> tasks{0}, without{0};
  for (int round = 0; round < 3; ++round) {
    parallel_for_ftz_daz(tbb::blocked_range<int>(0, 2000), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i != r.end(); ++i) {
        ++tasks;
        if (!ftz_daz_enabled()) ++without;
        spin();
      }
    });
    EXPECT_FALSE(ftz_daz_enabled()) << "the calling thread keeps IEEE mode";
  }
  EXPECT_EQ(tasks.load(), 6000);
  EXPECT_EQ(without.load(), 0);

  // Plain TBB work afterwards sees IEEE mode on every thread (the workers that ran the tasks
  // above are still in their dispatch loop).
  std::atomic<int> with{0};
  tbb::parallel_for(0, 2000, [&](int) {
    if (ftz_daz_enabled()) ++with;
    spin();
  });
  EXPECT_EQ(with.load(), 0);
}

// Embree's scene build sets FTZ/DAZ on the calling thread while it runs TBB tasks; a thread whose
// first TBB call that is must not keep them for its later TBB work (see embree_scene.cpp).
TEST(FtzDaz, EmbreeBuildOnAFreshThreadDoesNotLeak) {
  int with = -1;
  bool main_thread_ftz = true;
  std::thread fresh([&] {
    const auto caster = make_reference_caster("embree-packet16");
    caster->build(make_random_soup(20000, 3));
    main_thread_ftz = ftz_daz_enabled();
    std::atomic<int> n{0};
    tbb::parallel_for(0, 2000, [&](int) {
      if (ftz_daz_enabled()) ++n;
      spin();
    });
    with = n.load();
  });
  fresh.join();
  EXPECT_FALSE(main_thread_ftz);
  EXPECT_EQ(with, 0);
}

}  // namespace
}  // namespace oqbench
