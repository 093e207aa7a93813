#pragma once
// The session state as bytes that restore in another process: a Session saved in one Python
// process goes on, bit for bit, in a new one compiled from the same scene (python/README.md).
// A copy of SessionState is the in-process save; this is its byte form, the same fields.
#include <cstdint>
#include <span>
#include <vector>

#include "scenes/session/session.hpp"

namespace graspsim::scenes {

/// The byte form's version: bytes of another are refused (bump it when a field is added).
inline constexpr std::uint32_t kSessionBytesVersion = 1;

/// The header, then sim's, contact's and the hand's own byte forms, the whole hand's state (when
/// the scene has whole-hand contact), the clutches and the session's own fields. `scene_hash`
/// names the scene the state belongs to (the Python Session's: FNV-1a of its JSON document);
/// restore_session refuses bytes of another. The tick's device points are part of the state;
/// the devices themselves (outside the session) save theirs with haptics::Device::save_state.
std::vector<std::uint8_t> save_session(const SessionModel& model, const SessionState& state, std::uint64_t scene_hash);

/// Puts back bytes save_session wrote, into a state of `model`: the same bits as the saved state,
/// hash_session included (checked). Throws std::invalid_argument in one line saying why it cannot
/// (not a save, another version, another scene, truncated), the state then left as it was.
void restore_session(const SessionModel& model, std::span<const std::uint8_t> bytes, std::uint64_t scene_hash,
                     SessionState& state);

}  // namespace graspsim::scenes
