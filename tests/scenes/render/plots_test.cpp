// Plots: the gnuplot script of a finger puts all four panels on the run's time axis, leaves the
// slip trace blank while the finger is free, and a run too short to plot is refused by name.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "bench/render/demo_session.hpp"
#include "scenes/render/process.hpp"
#include "scenes/render/media.hpp"
#include "scenes/render/renderer.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::render {
namespace {

TEST(Plots, AllPanelsShareTheRunsTimeAxisAndAFreeFingerLeavesTheSlipTraceBlank) {
  const bench_render::DemoSession& demo = bench_render::demo();
  const scenes::Recording& rec = demo.run.recording;
  const std::string script = finger_plot_script(*demo.run.model, rec, 0);
  std::ostringstream range;
  range.precision(9);
  range << "set xrange [0:" << rec.at(rec.rows() - 1, 0) << "]\n";
  EXPECT_NE(script.find(range.str()), std::string::npos) << range.str();
  EXPECT_NEAR(rec.at(rec.rows() - 1, 0), 2.299, 1e-9);  // ticks 0 to 2299
  // the first row: the thumb is free (t = 0, no contact): time, F_n, F_t, bound, then '?' for slip
  const std::size_t first = script.find("$data << EOD\n") + 13;
  EXPECT_EQ(script.substr(first, script.find('\n', first) - first).substr(0, 10), "0 0 0 0 ? ");
}

TEST(Plots, ARunOfUnderTwoRowsIsRefusedByName) {
  if (!cli::program_on_path("gnuplot")) GTEST_SKIP() << "gnuplot is not on PATH";
  const bench_render::DemoSession& demo = bench_render::demo();
  const scenes::Recording empty = scenes::make_recording(*demo.run.model);
  try {
    make_plots(*demo.run.model, empty, testing::TempDir() + "/graspsim_no_plots");
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_STREQ(e.what(), "the run recorded 0 ticks: too few to plot");
  }
}

}  // namespace
}  // namespace graspsim::render
