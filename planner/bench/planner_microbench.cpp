// planner_microbench: Google Benchmark micro-benchmarks of SO3Plan (both variants, sigma_R = 1 deg,
// rho = 0.2 rad, seeded random pairs) and of the LCM request-to-reply round trip to a PlannerNode over
// UDP multicast with ttl=0 on loopback (the server runs in-process on its own thread with its own LCM
// instance). The round trip's percentiles are printed as a line
//   lcm_roundtrip variant=fast rt=R samples=N p50_us=X p99_us=Y max_us=Z timeouts=T
// and as benchmark counters. It runs twice: with normal time-sharing (rt=0) and with both threads at
// SCHED_FIFO priority 50 (rt=50, as `planner --rt_priority 50` serves); if SCHED_FIFO is refused that
// run is skipped with a message. The LCM URL is $FG_BENCH_LCM_URL, else a private port so other processes'
// traffic on the default URL cannot mix in.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "fg/common/bus.hpp"
#include "fg/common/channels.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/planner/cases.hpp"
#include "fg/planner/fast_planner.hpp"
#include "fg/planner/node.hpp"
#include "fg/planner/paper_planner.hpp"
#include "fg/common/realtime.hpp"

namespace {

using fg::planner::CasePair;
using fg::planner::kDegToRad;

constexpr double kRho = 0.2;
constexpr double kStep = 1.0 * kDegToRad;

const std::vector<CasePair>& pairs() {
  static const std::vector<CasePair> p = fg::planner::random_pairs(1000, 1);
  return p;
}

void BM_FastSolve(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    const CasePair& c = pairs()[i++ % pairs().size()];
    benchmark::DoNotOptimize(fg::planner::fast_solve(c.start, c.goal));
  }
}
BENCHMARK(BM_FastSolve);

void BM_FastPlan(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    const CasePair& c = pairs()[i++ % pairs().size()];
    benchmark::DoNotOptimize(fg::planner::fast_plan(c.start, c.goal, kStep));
  }
}
BENCHMARK(BM_FastPlan);

void BM_GoalManifoldBuild(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    const CasePair& c = pairs()[i++ % pairs().size()];
    fg::planner::GoalManifold m(c.goal, kStep);
    benchmark::DoNotOptimize(m.size());
  }
}
BENCHMARK(BM_GoalManifoldBuild)->Unit(benchmark::kMicrosecond);

// A new goal every call: the KD-tree is built each time (as in planner_bench over random cases).
void BM_PaperPlan(benchmark::State& state) {
  fg::planner::PaperPlanner dut;
  std::size_t i = 0;
  for (auto _ : state) {
    const CasePair& c = pairs()[i++ % pairs().size()];
    benchmark::DoNotOptimize(dut.plan(c.start, c.goal, kRho, kStep));
  }
}
BENCHMARK(BM_PaperPlan)->Unit(benchmark::kMillisecond);

// One goal, many starts: the KD-tree is reused (how a controller replans toward a fixed goal).
void BM_PaperPlanSameGoal(benchmark::State& state) {
  fg::planner::PaperPlanner dut;
  std::size_t i = 0;
  for (auto _ : state) {
    const CasePair& c = pairs()[i++ % pairs().size()];
    benchmark::DoNotOptimize(dut.plan(c.start, pairs()[0].goal, kRho, kStep));
  }
}
BENCHMARK(BM_PaperPlanSameGoal)->Unit(benchmark::kMillisecond);

std::string bench_url() {
  const char* env = std::getenv("FG_BENCH_LCM_URL");
  return env && *env ? env : "udpm://239.255.76.67:7689?ttl=0";
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

// Request-to-reply over LCM: publish a plan_request_t, wait for the plan_t with its request_id.
void BM_LcmRoundTrip(benchmark::State& state) {
  const auto variant = static_cast<int8_t>(state.range(0));
  const int rt = static_cast<int>(state.range(1));
  std::string why;
  if (rt > 0 && !fg::set_thread_realtime_priority(rt, &why)) {
    state.SkipWithError(("SCHED_FIFO refused: " + why).c_str());
    for (auto _ : state) {
    }
    return;
  }
  std::atomic<bool> stop{false};
  std::atomic<bool> ready{false};
  std::thread server([&] {
    if (rt > 0) fg::set_thread_realtime_priority(rt, nullptr);
    fg::Bus bus(bench_url());
    fg::planner::PlanService service;
    fg::planner::PlannerNode node(bus, service);
    ready = true;
    while (!stop) bus.wait_for(std::chrono::milliseconds(20));
  });
  while (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(1));

  fg::Bus bus(bench_url());
  fg::SafeSubscriber<fglcm::plan_t> replies(bus, fg::channels::kPlan);
  fglcm::plan_request_t req{};
  req.rho = kRho;
  req.step = kStep;
  req.variant = variant;
  std::vector<double> rtt_us;
  int64_t timeouts = 0;
  int64_t id = 0;
  std::size_t i = 0;
  // Let the server's socket join the group before timing.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  for (auto _ : state) {
    const CasePair& c = pairs()[i++ % pairs().size()];
    const double s[4] = {c.start.w(), c.start.x(), c.start.y(), c.start.z()};
    const double g[4] = {c.goal.w(), c.goal.x(), c.goal.y(), c.goal.z()};
    std::memcpy(req.start_orientation, s, sizeof s);
    std::memcpy(req.goal_orientation, g, sizeof g);
    req.request_id = ++id;
    const auto t0 = std::chrono::steady_clock::now();
    bus.publish(fg::channels::kPlanRequest, req);
    const auto deadline = t0 + std::chrono::milliseconds(200);
    bool got = false;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      bus.wait_for(std::chrono::milliseconds(200));
      got = replies.has_message() && replies.latest().request_id == id;
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (got) {
      rtt_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    } else {
      ++timeouts;
    }
  }
  stop = true;
  server.join();
  if (rt > 0) fg::set_thread_realtime_priority(0, nullptr);
  const double p50 = percentile(rtt_us, 50), p99 = percentile(rtt_us, 99), mx = percentile(rtt_us, 100);
  state.counters["p50_us"] = p50;
  state.counters["p99_us"] = p99;
  state.counters["timeouts"] = static_cast<double>(timeouts);
  std::printf("lcm_roundtrip variant=%s rt=%d samples=%zu p50_us=%.1f p99_us=%.1f max_us=%.1f timeouts=%lld\n",
              variant == fglcm::plan_request_t::VARIANT_PAPER ? "paper" : "fast", rt, rtt_us.size(), p50, p99, mx,
              static_cast<long long>(timeouts));
  std::fflush(stdout);
}
BENCHMARK(BM_LcmRoundTrip)
    ->ArgNames({"variant", "rt"})
    ->Args({fglcm::plan_request_t::VARIANT_FAST, 0})
    ->Args({fglcm::plan_request_t::VARIANT_FAST, 50})
    ->Iterations(5000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
