// The planner's transport: subscribes to PLAN_REQUEST on a Bus and answers every request on PLAN from
// inside the LCM handler (so a reply never waits for a loop tick). Kept apart from the pure planner
// library; the planner process, the LCM tests and the round-trip benchmark all use it.
#pragma once

#include <cstdint>
#include <string>

#include "fg/common/bus.hpp"
#include "fg/common/safe_subscriber.hpp"
#include "fg/planner/service.hpp"
#include "fglcm/plan_request_t.hpp"
#include "fglcm/plan_t.hpp"

namespace fg::planner {

class PlannerNode {
 public:
  // Both must outlive the node. Handlers run on the thread that services `bus`.
  PlannerNode(Bus& bus, PlanService& service);
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  // Datagrams on PLAN_REQUEST that did not decode as plan_request_t (no request_id: no reply possible).
  int64_t undecodable() const { return requests_.rejected(); }
  int64_t replies_failed() const { return replies_failed_; }
  // Requests answered with STATUS_BAD_REQUEST plus undecodable datagrams.
  int64_t rejected() const { return undecodable() + service_.counts().bad_request; }
  const PlanService& service() const { return service_; }

 private:
  void on_request(const fglcm::plan_request_t& req);

  Bus& bus_;
  PlanService& service_;
  SafeSubscriber<fglcm::plan_request_t> requests_;
  fglcm::plan_t reply_{};
  int64_t replies_failed_ = 0;
};

}  // namespace fg::planner
