// The hand avatar, the haptic fingers and each finger's device (backend, options, operator
// script, and the map from the device frame to the world).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "haptics/trajectory.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes::loader {
namespace {

const std::vector<std::string_view> kFingerList(kFingerNames.begin(), kFingerNames.end());

int read_finger_name(const JsonValue& v) {
  const std::string name = v.choice(kFingerList);
  return static_cast<int>(std::find(kFingerList.begin(), kFingerList.end(), name) - kFingerList.begin());
}

std::string option_text(const JsonValue& v) {
  if (v.is_string()) return v.string("");
  if (v.raw().is_boolean()) return v.boolean() ? "true" : "false";
  if (v.raw().is_number_integer() || v.raw().is_number_unsigned()) return v.raw().dump();
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v.number("an option value: a string, a number or true/false"));
  return text;
}

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && std::string_view(s).substr(s.size() - suffix.size()) == suffix;
}

TrajectoryDescription read_trajectory(const Context& c, const JsonValue& v) {
  TrajectoryDescription t;
  if (v.is_string()) {
    const std::string s = v.string("");
    const std::vector<std::string> names = haptics::Trajectory::builtin_names();
    if (std::find(names.begin(), names.end(), s) != names.end()) {
      t.builtin = s;
    } else if (ends_with(s, ".json") || ends_with(s, ".csv")) {
      // read here, with the scene: a missing or malformed file is the scene's error, before the
      // compile and long before the devices are made
      t.file = c.resolve(v, s);
      try {
        const haptics::Trajectory file = haptics::Trajectory::from_file(t.file);
        for (const haptics::Keyframe& k : file.keyframes()) t.keyframes.push_back({k.time_s, k.position_m, k.buttons});
        t.minimum_jerk = file.interpolation() == haptics::Interpolation::minimum_jerk;
        t.loop = file.loops();
      } catch (const std::exception& e) {
        v.fail_with(e.what());
      }
    } else {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      v.fail("a built-in trajectory (" + list + "), a .json or .csv trajectory file, or inline keyframes");
    }
    return t;
  }
  const KeyframeList list = read_keyframes(v, {"t_s", "position_m", "buttons"}, 1000000, [&](const JsonValue& k, double time) {
    FingertipKeyframe key;
    key.time_s = time;
    key.position_m = k.at("position_m", "the fingertip position in the device frame, metres").vec3("a position in metres");
    if (const auto b = k.find("buttons")) key.buttons = static_cast<std::uint32_t>(b->integer_in(0, 65535, "a button mask from 0 to 65535"));
    t.keyframes.push_back(key);
  });
  t.minimum_jerk = list.minimum_jerk;
  t.loop = list.loop;
  return t;
}

}  // namespace

DeviceDescription read_device(const Context& c, const JsonValue& v) {
  v.expect_keys({"backend", "index", "options", "trajectory", "operator", "map", "clutch_button"});
  DeviceDescription d;
  d.where = v.file() + ": " + v.pointer();
  d.backend = v.at("backend", "a device backend, e.g. \"scripted\", \"operator\", \"falcon\"").string("a backend name");
  if (const auto i = v.find("index")) d.index = i->integer_in(0, 255, "a device index from 0 to 255");
  if (const auto o = v.find("options")) {
    if (!o->is_object()) o->fail("an object of backend options, e.g. {\"firmware\": \"falcon.bin\"}");
    for (const auto& item : o->raw().items()) {
      const JsonValue option = o->at(item.key(), "");
      std::string value = option_text(option);
      // the options that name a file (a replayed log, the Falcon's firmware) are found beside
      // the scene, as every file a scene names is, not in whatever folder the program runs in
      if (item.key() == "file" || item.key() == "firmware") value = c.resolve(option, value);
      d.options.emplace_back(item.key(), std::move(value));
    }
  }
  const bool scripted = d.backend == "scripted" || d.backend == "operator";
  if (const auto t = v.find("trajectory")) {
    if (!scripted) t->fail_with("only the scripted and operator backends follow a trajectory");
    d.trajectory = read_trajectory(c, *t);
  } else if (scripted) {
    v.fail_with("missing key \"trajectory\": a " + d.backend + " device needs one (a built-in name, a file, or keyframes)");
  }
  if (const auto op = v.find("operator")) {
    if (d.backend != "operator") op->fail_with("\"operator\" (the virtual finger's impedance) is for the operator backend only");
    op->expect_keys({"mass_kg", "stiffness_n_per_m", "damping_ns_per_m"});
    if (const auto x = op->find("mass_kg")) d.impedance.mass_kg = x->number_in(1e-3, 10.0, "a mass from 1e-3 to 10 kg");
    if (const auto x = op->find("stiffness_n_per_m")) d.impedance.stiffness_n_per_m = x->number_in(1.0, 1e5, "a stiffness from 1 to 1e5 N/m");
    if (const auto x = op->find("damping_ns_per_m")) d.impedance.damping_ns_per_m = x->number_in(0.0, 1e3, "a damping from 0 to 1e3 Ns/m");
  }
  if (const auto m = v.find("map")) d.map = read_map(*m);
  if (const auto b = v.find("clutch_button")) d.map.clutch_button = b->integer_in(0, 31, "a button number from 0 to 31");
  return d;
}

namespace {

FingerDescription read_finger(const Context& c, const JsonValue& v) {
  v.expect_keys({"finger", "radius_m", "stiffness_n_per_m", "damping_ns_per_m", "hysteresis", "material", "torsion", "device"});
  FingerDescription f;
  f.finger = read_finger_name(v.at("finger", "which finger: thumb, index, middle, ring or pinky"));
  if (const auto x = v.find("radius_m")) f.radius_m = x->number_in(0.0, 0.05, "a proxy radius from 0 (a point) to 0.05 m");
  if (const auto x = v.find("stiffness_n_per_m")) f.stiffness_n_per_m = x->number_in(1.0, 1e5, "a coupling stiffness from 1 to 1e5 N/m");
  if (const auto x = v.find("damping_ns_per_m")) f.damping_ns_per_m = x->number_in(0.0, 1e3, "a coupling damping from 0 to 1e3 Ns/m");
  if (const auto x = v.find("hysteresis")) f.hysteresis = x->number_in(0.0, 1.0, "a re-stick hysteresis from 0 to 1");
  if (const auto x = v.find("material")) f.material = read_material_name(c, *x);
  if (const auto t = v.find("torsion")) {
    t->expect_keys({"stiffness_n_m_per_rad", "damping_n_m_s_per_rad", "limit_curve"});
    if (const auto x = t->find("stiffness_n_m_per_rad")) {
      f.torsional_stiffness_n_m_per_rad = x->number_in(0.0, 100.0, "a torsional stiffness from 0 to 100 N m/rad");
    }
    if (const auto x = t->find("damping_n_m_s_per_rad")) {
      f.torsional_damping_n_m_s_per_rad = x->number_in(0.0, 10.0, "a torsional damping from 0 to 10 N m s/rad");
    }
    if (const auto x = t->find("limit_curve")) f.limit_curve = x->boolean();
  }
  f.device = read_device(c, v.at("device", "the finger's device {\"backend\": ...}"));
  return f;
}

}  // namespace

DeviceMap read_map(const JsonValue& v) {
  v.expect_keys({"scale", "orientation", "offset_m", "force_scale"});
  DeviceMap m;
  if (const auto x = v.find("scale")) m.scale = x->number_in(1e-3, 1e3, "a workspace scale from 1e-3 to 1e3");
  if (const auto x = v.find("orientation")) m.orientation = read_orientation(*x);
  if (const auto x = v.find("offset_m")) m.offset_m = x->vec3("an offset in metres");
  if (const auto x = v.find("force_scale")) m.force_scale = x->number_in(0.0, 100.0, "a force scale from 0 to 100");
  return m;
}

// "wrist": {"rotation_gain_rad_per_n_m": k_r, "rotation_stiffness_n_m_per_rad": k_r0,
//           "range_deg": {"flexion": 70, "deviation": 20, "twist": [-80, 80]}}
void read_wrist_rotation(const JsonValue& w, HandDescription& h) {
  w.expect_keys({"rotation_gain_rad_per_n_m", "rotation_stiffness_n_m_per_rad", "range_deg"});
  // k_r k_vc sum |p_i - p_w|^2 is the turn's loop gain per tick (1.4 k_r for a pinch): far past 1
  // the wrist rings, past 10 it flies whatever the hand
  if (const auto x = w.find("rotation_gain_rad_per_n_m")) {
    h.wrist_rotation_gain_rad_per_n_m = x->number_in(0.0, 10.0, "a wrist rotation gain from 0 to 10 rad per N m per tick (0: the wrist does not turn)");
  }
  if (const auto x = w.find("rotation_stiffness_n_m_per_rad")) {
    h.wrist_rotation_stiffness_n_m_per_rad = x->number_in(0.0, 10.0, "a wrist rotation stiffness from 0 to 10 N m/rad");
  }
  if (const auto r = w.find("range_deg")) {
    r->expect_keys({"flexion", "deviation", "twist"});
    if (const auto x = r->find("flexion")) h.wrist_flexion_deg = x->number_in(1.0, 90.0, "a flexion/extension range from 1 to 90 deg");
    if (const auto x = r->find("deviation")) h.wrist_deviation_deg = x->number_in(1.0, 90.0, "a radial/ulnar deviation range from 1 to 90 deg");
    if (const auto t = r->find("twist")) {
      const auto pair = t->elements("[least, most] twist about the hand's long axis in deg, least <= 0 <= most", 2, 2);
      h.wrist_twist_min_deg = pair[0].number_in(-180.0, 0.0, "a least twist from -180 to 0 deg");
      h.wrist_twist_max_deg = pair[1].number_in(0.0, 180.0, "a most twist from 0 to 180 deg");
    }
  }
}

void read_hand(Context& c, const JsonValue& v) {
  v.expect_keys({"side", "synergies", "scale", "distal_lengths_m", "gains", "wrist", "start", "contact",
                 "joint_stiffness_n_m_per_rad", "segment_force_limit_n", "segment_friction", "synergy_reaction_gain",
                 "wrist_from"});
  HandDescription h;
  if (const auto x = v.find("side")) h.side = x->choice({"left", "right"}) == "left" ? HandDescription::Side::left : HandDescription::Side::right;
  if (const auto x = v.find("synergies")) h.synergies = x->integer_in(1, 15, "a synergy count n_z from 1 to 15");
  if (const auto x = v.find("scale")) h.scale = x->number_in(0.5, 2.0, "a hand scale from 0.5 to 2");
  if (const auto d = v.find("distal_lengths_m")) {
    // the seed paper sizes its hand by the two measured distal phalanges (section 4)
    d->expect_keys({"thumb", "index"});
    if (const auto x = d->find("thumb")) h.thumb_distal_m = x->number_in(0.01, 0.04, "a distal phalanx length from 0.01 to 0.04 m");
    if (const auto x = d->find("index")) h.index_distal_m = x->number_in(0.01, 0.04, "a distal phalanx length from 0.01 to 0.04 m");
    if (v.has("scale")) d->fail_with("give \"scale\" or \"distal_lengths_m\", not both");
  }
  if (const auto g = v.find("gains")) {
    g->expect_keys({"spring_n_per_m", "synergy_gain_rad_per_n_m", "damping_m2_per_rad2", "posture_stiffness_n_m_per_rad",
                    "wrist_gain_m_per_n", "max_stretch_m"});
    const auto gain = [&](const char* key, double lo, double hi, std::optional<double>& out) {
      if (const auto x = g->find(key)) out = x->number_in(lo, hi, "a gain from " + std::to_string(lo) + " to " + std::to_string(hi));
    };
    gain("spring_n_per_m", 0.0, 1e4, h.spring_n_per_m);
    gain("synergy_gain_rad_per_n_m", 0.0, 1e5, h.synergy_gain_rad_per_n_m);
    gain("damping_m2_per_rad2", 1e-12, 1.0, h.damping_m2_per_rad2);
    gain("posture_stiffness_n_m_per_rad", 0.0, 1.0, h.posture_stiffness_n_m_per_rad);
    gain("wrist_gain_m_per_n", 0.0, 0.1, h.wrist_gain_m_per_n);
    gain("max_stretch_m", 1e-4, 1.0, h.max_stretch_m);
  }
  if (const auto w = v.find("wrist")) read_wrist_rotation(*w, h);
  if (const auto w = v.find("wrist_from")) read_wrist_from(c, *w, h);
  if (const auto s = v.find("start")) {
    s->expect_keys({"z", "wrist"});
    if (const auto z = s->find("z")) {
      for (const JsonValue& x : z->elements("an array of synergy coordinates", 1, 15)) h.start_z.push_back(x.number_in(-10.0, 10.0, "a synergy coordinate from -10 to 10"));
      if (static_cast<int>(h.start_z.size()) != h.synergies) {
        z->fail("an array of " + std::to_string(h.synergies) + " synergy coordinates (one per synergy)");
      }
    }
    if (const auto w = s->find("wrist")) h.wrist = read_pose(*w);
  }
  if (const auto x = v.find("contact")) h.whole_hand_contact = x->choice({"fingertips", "whole"}) == "whole";
  if (const auto x = v.find("joint_stiffness_n_m_per_rad")) {
    h.joint_stiffness_n_m_per_rad = x->number_in(0.01, 100.0, "a joint stiffness from 0.01 to 100 N m/rad");
  }
  if (const auto x = v.find("segment_force_limit_n")) h.segment_force_limit_n = x->number_in(0.01, 1000.0, "a force from 0.01 to 1000 N");
  if (const auto x = v.find("segment_friction")) h.segment_friction = x->number_in(0.0, 2.0, "a friction coefficient from 0 to 2");
  if (const auto x = v.find("synergy_reaction_gain")) {
    h.synergy_reaction_gain = x->number_in(0.0, 1.0, "a gain from 0 to 1 (z per N m per tick; default 0.01)");
  }
  if (!h.whole_hand_contact) {
    for (const char* key : {"joint_stiffness_n_m_per_rad", "segment_force_limit_n", "segment_friction", "synergy_reaction_gain"})
      if (const auto x = v.find(key)) x->fail_with(std::string("\"") + key + "\" is for \"contact\": \"whole\": add it, or remove the key");
  }
  if (h.wrist_from) {
    // the palm is set each tick from outside: nothing of the controller's may move it
    const JsonValue w = v.at("wrist_from", "");
    if (v.has("wrist")) w.fail_with("\"wrist_from\" sets the palm each tick: remove \"wrist\" (the turn's gains and range)");
    if (const auto g = v.find("gains"); g && g->has("wrist_gain_m_per_n"))
      w.fail_with("\"wrist_from\" sets the palm each tick: remove \"gains\": {\"wrist_gain_m_per_n\"} (eq. 5's wrist gain)");
    const auto s = v.find("start");
    if (h.wrist_from->device) {
      // the device gives the palm's origin; its start orientation is the palm's turn at rest
      if (s && s->has("wrist") && s->at("wrist", "").has("position_m"))
        s->at("wrist", "").at("position_m", "").fail_with("the wrist device sets the palm's origin each tick: remove \"position_m\" "
                                                        "(\"orientation\" is the palm's turn with the device at rest)");
    } else if (s && s->has("wrist")) {
      w.fail_with("\"wrist_from\" sets the palm each tick, from its recording's first frame on: remove \"start\": {\"wrist\"}");
    }
  }
  c.scene.hand = h;
}

void read_fingers(Context& c, const JsonValue& v) {
  const auto list = v.elements("an array of haptic fingers", 0, 5);
  for (const JsonValue& f : list) {
    FingerDescription finger = read_finger(c, f);
    for (const FingerDescription& other : c.scene.fingers) {
      if (other.finger == finger.finger) {
        f.at("finger", "").fail_with("a second \"" + std::string(kFingerNames[static_cast<std::size_t>(finger.finger)]) +
                                     "\": each finger has one device");
      }
    }
    c.scene.fingers.push_back(finger);
  }
  for (const SceneObject& o : c.scene.objects) {
    if (std::find(kFingerNames.begin(), kFingerNames.end(), o.name) != kFingerNames.end()) {
      v.fail_with("an object is named \"" + o.name + "\" like a finger: rename it (forces.csv columns would clash)");
    }
  }
}

}  // namespace graspsim::scenes::loader
