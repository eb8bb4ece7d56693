// Reading messages back from an LCM log (lcm-logger's run.lcmlog): an event decodes as a message only if it
// decodes to exactly its recorded size, as SafeSubscriber requires of a live datagram. The offline tools
// (score_run, tracker_replay, render_run) count what fails and go on.
#pragma once

#include <string>

#include <lcm/lcm-cpp.hpp>

#include "fg/common/validate.hpp"

namespace fg {

// True if the event decodes as Msg to exactly its length.
template <class Msg>
bool decode_exact(const lcm::LogEvent& e, Msg* m) {
  return m->decode(e.data, 0, e.datalen) == e.datalen;
}

// decode_exact, and the message passes fg::validate (no NaN, values in range); *why says what failed.
template <class Msg>
bool decode_valid(const lcm::LogEvent& e, Msg* m, std::string* why) {
  if (!decode_exact(e, m)) {
    if (why != nullptr) *why = "does not decode as its type";
    return false;
  }
  return validate(*m, why);
}

}  // namespace fg
