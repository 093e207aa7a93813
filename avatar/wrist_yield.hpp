#pragma once
// The wrist yielding to what the joints cannot take (issue 24). The soft hand (soft_hand.hpp)
// lets each finger's joints give way about the synergies' reference; where a joint is at its
// range the finger cannot, and a segment pressed into the table stays in (up to 2.9 mm in the
// paper demo). The rest of the reaction, for each such contact the force that would close its
// remaining depth through its own compliance (SoftHandResult::unheld_n, along its normal), joins
// the couplings' force in the wrist's translation of eq. 5:
//     P_w <- P_w + k_w sum_i n_i r_i                 (on the palm's start axes)
// with the paper's k_w (ControllerGains::wrist_gain_m_per_n), so the hand is lifted off the
// table as a finger's spring would lift it, until the couplings' pull on the wrist balances it:
// the hand rests where the table, the joints' ranges and the two proxies agree. k_w = 0 (a palm
// held still) leaves the wrist where it is. The wrist's turn is left alone.
// A step is at most max_step_m long (the caller's contact margin, 5 mm): r_i = depth_i / W_ii
// is unbounded where a contact is near its joint (W_ii small), and a start posture overlapping
// an object asked for metres in one tick (the hand was thrown 1.2 m); past the margin the next
// tick would not even see the contacts that pushed it. Inside the bound the step is eq. 5's as it
// was. It is not deadbeat: k_w / W_ii is 18.7 for the test's contact 2 mm in, so a wrist free of
// the couplings would overshoot; in the scenes the couplings' pull back balances it (avatar/
// README.md, "The wrist yielding", has the deadbeat form measured against it).
#include <span>

#include "avatar/controller.hpp"
#include "avatar/soft_hand.hpp"

namespace graspsim::avatar {

/// Moves state.wrist_m by k_w sum_i n_i r_i, at most max_step_m; returns that force (world, N).
/// Allocates nothing.
glm::dvec3 yield_wrist(const HandModel& model, std::span<const SegmentContact> contacts, const SoftHandResult& soft, double max_step_m,
                       HandState& state);

}  // namespace graspsim::avatar
