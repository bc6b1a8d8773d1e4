// The run record's per-sample storage (SampleColumns: by quantity, the run file's layout) and the
// recorder handing its record over without a copy.
#include <gtest/gtest.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "lvsim/sim/run_recorder.hpp"

using namespace lvsim;

namespace {

std::vector<double> values(const Eigen::Map<const Eigen::VectorXd>& c) { return {c.data(), c.data() + c.size()}; }

TEST(SampleColumns, KeepsEachQuantityContiguousAndGathersRows) {
  SampleColumns c(3);
  EXPECT_EQ(c.width(), 3u);
  EXPECT_TRUE(c.empty());
  c.reserve(100);
  EXPECT_EQ(c.size(), 0u);  // reserving adds no sample
  c.push_back(Eigen::Vector3d(1, 2, 3));
  c.push_back(Eigen::Vector3d(4, 5, 6));
  const Eigen::VectorXd block = (Eigen::VectorXd(6) << 0, 7, 8, 9, 0, 0).finished();
  c.push_back(block.segment(1, 3));  // a segment of a longer vector is a sample too
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(values(c.column(0)), (std::vector<double>{1, 4, 7}));
  EXPECT_EQ(values(c.column(1)), (std::vector<double>{2, 5, 8}));
  EXPECT_EQ(values(c.column(2)), (std::vector<double>{3, 6, 9}));
  EXPECT_EQ(c.row(1), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(c.back(), Eigen::Vector3d(7, 8, 9));
}

// Growing past the reserved room (and past the first block) moves every column intact; a copy holds
// the same samples, and the moved-from columns are empty.
TEST(SampleColumns, KeepsItsSamplesThroughGrowthCopyAndMove) {
  SampleColumns c(2);
  c.reserve(3);
  for (int k = 0; k < 100; ++k) c.push_back(Eigen::Vector2d(k, -0.5 * k));
  ASSERT_EQ(c.size(), 100u);
  for (std::size_t k = 0; k < 100; ++k) EXPECT_EQ(c.row(k), Eigen::Vector2d(k, -0.5 * k)) << k;
  const SampleColumns copy = c;
  EXPECT_EQ(values(copy.column(1)), values(c.column(1)));
  SampleColumns assigned(5);
  assigned = copy;
  EXPECT_EQ(assigned.width(), 2u);
  EXPECT_EQ(values(assigned.column(0)), values(c.column(0)));
  SampleColumns moved = std::move(c);
  EXPECT_EQ(moved.size(), 100u);
  EXPECT_EQ(moved.back(), Eigen::Vector2d(99, -49.5));
  EXPECT_TRUE(c.empty());  // NOLINT(bugprone-use-after-move): the moved-from state is specified
  moved.push_back(Eigen::Vector2d(1, 1));  // grows again after the move
  EXPECT_EQ(moved.row(100), Eigen::Vector2d(1, 1));
}

TEST(SampleColumns, RefusesSamplesOfAnotherWidthAndRowsPastTheEnd) {
  SampleColumns c(2);
  c.push_back(Eigen::Vector2d(1, 2));
  EXPECT_THROW(c.push_back(Eigen::Vector3d(1, 2, 3)), std::invalid_argument);
  EXPECT_EQ(c.size(), 1u);  // the refused sample left nothing behind
  EXPECT_EQ(values(c.column(1)), (std::vector<double>{2}));
  EXPECT_THROW(c.row(1), std::out_of_range);
  EXPECT_THROW(c.column(2), std::out_of_range);
  SampleColumns none(0);  // no quantities: the samples are still counted
  none.push_back(Eigen::VectorXd());
  EXPECT_EQ(none.size(), 1u);
  EXPECT_EQ(none.row(0).size(), 0);
}

RunNames twoStates() { return {{"a", "b"}, {"m", "m/s"}, {"a", "b", "c"}, {"m", "m/s", "1"}}; }

// y' = (b, -a), outputs (a, b, a + b): a closed form the recorded values are compared with exactly.
void evalTwoStates(double, const Eigen::VectorXd& y, int, Eigen::VectorXd& ydot, Eigen::VectorXd& out) {
  ydot << y(1), -y(0);
  out << y(0), y(1), y(0) + y(1);
}

TEST(RunRecorder, HandsItsRecordOverAsRecorded) {
  RunRecorder rec(twoStates(), evalTwoStates);
  rec.reserve(8);
  for (int k = 0; k < 5; ++k) rec.sample(0.1 * k, Eigen::Vector2d(k, 2 * k), k % 2, k == 2);
  const RunRecord copy = rec.record();
  const RunRecord r = rec.takeRecord();
  EXPECT_EQ(r.t, copy.t);
  ASSERT_EQ(r.y.size(), 5u);
  ASSERT_EQ(r.outputs.width(), 3u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(values(r.y.column(j)), values(copy.y.column(j)));
    EXPECT_EQ(values(r.ydot.column(j)), values(copy.ydot.column(j)));
  }
  EXPECT_EQ(values(r.ydot.column(1)), (std::vector<double>{0, -1, -2, -3, -4}));
  EXPECT_EQ(values(r.outputs.column(2)), (std::vector<double>{0, 3, 6, 9, 12}));
  EXPECT_EQ(r.mode, (std::vector<int>{0, 1, 0, 1, 0}));
  EXPECT_EQ(r.is_event, (std::vector<std::int8_t>{0, 0, 1, 0, 0}));
  EXPECT_EQ(r.names.output_names, twoStates().output_names);
}

TEST(RunRecorder, RefusesAStateOfTheWrongSizeWithoutRecordingIt) {
  RunRecorder rec(twoStates(), evalTwoStates);
  rec.sample(0, Eigen::Vector2d(1, 2), 0, false);
  EXPECT_THROW(rec.sample(1, Eigen::Vector3d(1, 2, 3), 0, false), std::invalid_argument);
  const RunRecord& r = rec.record();
  EXPECT_EQ(r.t.size(), 1u);
  EXPECT_EQ(r.y.size(), 1u);
  EXPECT_EQ(r.outputs.size(), 1u);
}

}  // namespace
