#include "fg/planner/node.hpp"

#include "fg/common/channels.hpp"
#include "fg/common/clock.hpp"
#include "fg/common/log.hpp"

namespace fg::planner {

// The subscriber's validator is the structural one (it decoded to exactly the datagram's size): a
// decoded but invalid request must reach the service to get its error reply.
PlannerNode::PlannerNode(Bus& bus, PlanService& service)
    : bus_(bus), service_(service), requests_(bus, channels::kPlanRequest) {
  requests_.set_callback([this](const fglcm::plan_request_t& req) { on_request(req); });
}

void PlannerNode::on_request(const fglcm::plan_request_t& req) {
  service_.handle(req, wall_utime(), &reply_);
  if (!bus_.publish(channels::kPlan, reply_)) ++replies_failed_;
  if (reply_.status == fglcm::plan_t::STATUS_BAD_REQUEST) {
    const int64_t n = service_.counts().bad_request;
    // First 10, then every 1000th: visible without flooding the log under a hostile sender.
    if (n <= 10 || n % 1000 == 0)
      FG_LOG_WARN("bad request #%lld: %s", static_cast<long long>(n), service_.last_error().c_str());
  }
}

}  // namespace fg::planner
