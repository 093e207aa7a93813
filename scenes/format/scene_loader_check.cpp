// Scheduled forces on objects, the camera, the outputs and the expectations of `graspsim check`.
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "scenes/format/expect_hash.hpp"
#include "scenes/format/quantities.hpp"
#include "scenes/format/scene_loader_parts.hpp"

namespace graspsim::scenes::loader {
namespace {

// "ball.z_m" or "thumb.normal_force_n": a subject of this scene and one of its quantities.
// True when the quantity is a vector.
bool check_quantity(const Context& c, const JsonValue& v, const std::string& q) {
  const std::size_t dot = q.find('.');
  const std::string subject = q.substr(0, dot == std::string::npos ? q.size() : dot);
  const std::string name = dot == std::string::npos ? "" : q.substr(dot + 1);
  std::vector<std::string_view> subjects;
  std::vector<std::string_view> known;
  std::vector<std::string_view> vectors;
  bool found = false;
  for (const FingerDescription& f : c.scene.fingers) {
    subjects.push_back(kFingerNames[static_cast<std::size_t>(f.finger)]);
    if (subject == kFingerNames[static_cast<std::size_t>(f.finger)]) {
      found = true;
      for (const QuantityInfo& info : kFingerQuantities) known.push_back(info.name);
      for (const QuantityInfo& info : kDerivedFingerQuantities) known.push_back(info.name), vectors.push_back(info.name);
    }
  }
  for (const SceneObject& o : c.scene.objects) {
    subjects.push_back(o.name);
    if (subject == o.name) {
      found = true;
      for (const QuantityInfo& info : kObjectQuantities) known.push_back(info.name);
      if (c.scene.hand && c.scene.hand->whole_hand_contact)
        for (const QuantityInfo& info : kHandObjectQuantities) known.push_back(info.name);
      const auto& graded = c.scene.outputs.grasp_quality;
      const bool grasp = std::any_of(graded.begin(), graded.end(), [&](std::uint32_t i) { return c.scene.objects[i].name == o.name; });
      if (grasp) {
        for (const QuantityInfo& info : kGraspQuantities) known.push_back(info.name);
      } else if (name.starts_with("grasp_")) {
        v.fail_with("\"" + q + "\": add \"" + o.name + "\" to \"outputs\": {\"grasp_quality\": [...]} to record its grasp quality");
      }
      for (const QuantityInfo& info : kDerivedObjectQuantities) {
        known.push_back(info.name);
        if (info.vector) vectors.push_back(info.name);
      }
    }
  }
  std::vector<std::string> pairs;  // "a/b" of the recorded contacts
  for (const RecordedContact& p : c.scene.outputs.contacts) pairs.push_back(c.scene.objects[p.a].name + "/" + c.scene.objects[p.b].name);
  for (const std::string& p : pairs) {
    subjects.push_back(p);
    if (subject == p) {
      found = true;
      for (const QuantityInfo& info : kContactQuantities) known.push_back(info.name);
    }
  }
  // "hand.<segment>.<quantity>" of a hand with whole-hand contact (its columns, quantities.hpp)
  std::vector<std::string> segment_columns;
  if (c.scene.hand && c.scene.hand->whole_hand_contact) {
    subjects.push_back("hand");
    if (subject == "hand") {
      found = true;
      static constexpr std::array<const char*, 4> kBones = {"mc", "pp", "mp", "dp"};
      for (std::size_t s = 0; s <= kFingerNames.size() * kBones.size(); ++s) {
        if (!recorded_segment(static_cast<int>(s))) continue;
        const std::string segment = s == kFingerNames.size() * kBones.size()
                                        ? std::string("palm")
                                        : std::string(kFingerNames[s / kBones.size()]) + "." + kBones[s % kBones.size()];
        for (const QuantityInfo& info : kSegmentQuantities) segment_columns.push_back(segment + "." + std::string(info.name));
      }
      for (const std::string& n : segment_columns) known.push_back(n);
    }
  }
  if (!found && subject == "hand") {
    v.fail_with("\"" + q + "\": the hand's segments are recorded with whole-hand contact: add \"hand\": {\"contact\": \"whole\"}, or remove the expectation");
  }
  if (!found && subject.find('/') != std::string::npos) {
    v.fail_with("\"" + subject + "\" is no recorded contact: add [\"" + subject.substr(0, subject.find('/')) + "\", \"" +
                subject.substr(subject.find('/') + 1) + "\"] to \"outputs\": {\"contacts\": [...]}");
  }
  if (!found) {
    const std::string near = nearest_word(subject, subjects);
    v.fail_with("\"" + q + "\" names no haptic finger or object of this scene" +
                (near.empty() ? std::string() : " (did you mean \"" + near + "\"?)") +
                "; write <finger or object>.<quantity>, e.g. ball.z_m (scenes/README.md lists them)");
  }
  if (name == "touching") v.fail_with("\"" + q + "\" is a name, not a number: it cannot be compared with a bound");
  if (std::find(known.begin(), known.end(), name) == known.end()) {
    const std::string near = nearest_word(name, known);
    v.fail_with("\"" + q + "\": \"" + subject + "\" has no quantity \"" + name + "\"" +
                (near.empty() ? std::string() : " (did you mean \"" + near + "\"?)"));
  }
  return std::find(vectors.begin(), vectors.end(), name) != vectors.end();
}

std::pair<double, double> read_interval(const Context& c, const JsonValue& v) {
  const auto e = v.elements("an interval [from_s, to_s]", 2, 2);
  const double a = e[0].non_negative("a time in seconds");
  const double b = e[1].non_negative("a time in seconds");
  if (!(b >= a)) e[1].fail("an end no earlier than the start");
  if (b > c.scene.duration_s + 1e-9) e[1].fail("a time within the scene's duration_s (" + std::to_string(c.scene.duration_s) + ")");
  return {a, b};
}

// The subject of a cone/held/slipped/no_penetration line: "all" or a finger or object name.
std::string read_subject(const Context& c, const JsonValue& v, bool fingers) {
  const std::string s = v.string("\"all\" or a name");
  if (s == "all") return "";
  std::vector<std::string_view> known{"all"};
  if (fingers) {
    for (const FingerDescription& f : c.scene.fingers) {
      if (s == kFingerNames[static_cast<std::size_t>(f.finger)]) return s;
      known.push_back(kFingerNames[static_cast<std::size_t>(f.finger)]);
    }
  } else {
    for (const SceneObject& o : c.scene.objects) {
      if (s == o.name && o.motion == Motion::dynamic) return s;
      if (o.motion == Motion::dynamic) known.push_back(o.name);
    }
  }
  const std::string near = nearest_word(s, known);
  v.fail_with("\"" + s + "\" is not " + (fingers ? "a haptic finger" : "a dynamic object") + " of this scene" +
              (near.empty() ? std::string() : " (did you mean \"" + near + "\"?)"));
}

// {"grasp_quality": "ball", "at_least": 0.05, "over_s": [a, b]}: the L1 epsilon at every row of
// the interval (its minimum) at least the bound
Expectation read_grasp_expectation(const Context& c, const JsonValue& v, const JsonValue& g, Expectation e) {
  e.kind = Expectation::Kind::grasp_quality;
  e.subject = g.string("an object name");
  const auto& graded = c.scene.outputs.grasp_quality;
  if (std::none_of(graded.begin(), graded.end(), [&](std::uint32_t i) { return c.scene.objects[i].name == e.subject; })) {
    g.fail_with("\"" + e.subject + "\" is not in \"outputs\": {\"grasp_quality\": [...]}: add it there to record its grasp quality");
  }
  if (!v.has("over_s")) v.fail_with("missing key \"over_s\": the interval over which the grasp holds");
  e.at_least = v.at("at_least", "the least epsilon over the interval").number_in(0.0, 10.0, "an epsilon from 0 to 10");
  for (const char* key : {"axis", "statistic", "at_most", "between_s", "at_s", "turned_about_gravity_deg", "within", "tolerance",
                          "tolerance_m", "tolerance_n", "tolerance_rad", "before_clamp"}) {
    if (v.has(key)) v.at(key, "").fail_with(std::string("\"") + key + "\" is not for grasp_quality: give \"at_least\" and \"over_s\"");
  }
  return e;
}

Expectation read_expectation(const Context& c, const JsonValue& v) {
  v.expect_keys({"label", "quantity", "axis", "at_s", "over_s", "statistic", "at_least", "at_most", "friction_cone",
                 "between_s", "held", "slipped", "no_penetration", "tolerance", "tolerance_m", "tolerance_n", "tolerance_rad",
                 "before_clamp", "turned_about_gravity_deg", "within", "grasp_quality"});
  Expectation e;
  const int kinds = int(v.has("quantity")) + int(v.has("friction_cone")) + int(v.has("held")) + int(v.has("slipped")) +
                    int(v.has("no_penetration")) + int(v.has("grasp_quality"));
  if (kinds != 1) {
    v.fail("an expectation with exactly one of \"quantity\", \"friction_cone\", \"held\", \"slipped\", \"no_penetration\", \"grasp_quality\"");
  }
  if (const auto l = v.find("label")) e.label = l->string("a label");
  e.to_s = c.scene.duration_s;
  if (int(v.has("at_s")) + int(v.has("over_s")) + int(v.has("between_s")) > 1) {
    v.fail_with("give one of \"at_s\", \"over_s\" and \"between_s\"");
  }
  if (const auto t = v.find("at_s")) {
    e.from_s = e.to_s = t->number_in(0.0, c.scene.duration_s, "a time within the scene's duration");
  }
  if (const auto o = v.find("over_s")) std::tie(e.from_s, e.to_s) = read_interval(c, *o);
  if (const auto q = v.find("quantity")) {
    e.kind = Expectation::Kind::quantity;
    e.quantity = q->string("<finger or object>.<quantity>");
    const bool vector = check_quantity(c, *q, e.quantity);
    if (const auto a = v.find("axis")) {
      e.axis = a->vec3("a world axis");
      if (!(glm::length(e.axis) > 1e-12)) a->fail("a non-zero axis");
      e.axis = glm::normalize(e.axis);
    }
    const bool rotation = e.quantity.size() > 19 && e.quantity.ends_with(".rotation_about_rad");
    if (rotation && !v.has("axis")) v.fail_with("missing key \"axis\": rotation_about_rad is about a world axis");
    if (!rotation && !vector && v.has("axis")) {
      v.at("axis", "").fail_with("\"axis\" is for rotation_about_rad and for projecting a vector quantity (scenes/README.md)");
    }
    e.project = vector && v.has("axis");
    if (const auto d = v.find("between_s")) {
      // the change from the first time to the second, the later
      const auto t = d->elements("two times [t1_s, t2_s]", 2, 2);
      e.from_s = t[0].number_in(0.0, c.scene.duration_s, "a time within the scene's duration");
      e.to_s = t[1].number_in(0.0, c.scene.duration_s, "a time within the scene's duration");
      if (!(e.to_s > e.from_s)) t[1].fail("a time after the first");
      if (v.has("statistic")) v.at("statistic", "").fail_with("\"between_s\" is a difference: remove the statistic");
      e.statistic = Expectation::Statistic::difference;
    } else if (const auto s = v.find("statistic")) {
      const std::string st = s->choice({"min", "max", "mean", "final", "drift", "slope", "acceleration"});
      if (!v.has("over_s")) s->fail_with("a statistic is taken over an interval: add \"over_s\": [from_s, to_s]");
      e.statistic = st == "min" ? Expectation::Statistic::min : st == "max" ? Expectation::Statistic::max
                    : st == "mean" ? Expectation::Statistic::mean : st == "final" ? Expectation::Statistic::final
                    : st == "drift" ? Expectation::Statistic::drift : st == "slope" ? Expectation::Statistic::slope
                                    : Expectation::Statistic::acceleration;
    } else {
      if (v.has("over_s")) v.fail_with("an interval needs a \"statistic\": min, max, mean, final, drift, slope or acceleration");
      if (!v.has("at_s")) v.fail_with("missing key \"at_s\", \"over_s\" or \"between_s\": when to compare");
      e.statistic = Expectation::Statistic::at;
    }
    if (const auto b = v.find("at_least")) e.at_least = b->number("a bound");
    if (const auto b = v.find("at_most")) e.at_most = b->number("a bound");
    if (!e.at_least && !e.at_most) v.fail_with("missing key \"at_least\" or \"at_most\": the bound to compare with");
    if (e.at_least && e.at_most && *e.at_least > *e.at_most) v.fail_with("\"at_least\" is above \"at_most\"");
    if (const auto t = v.find("turned_about_gravity_deg")) {
      for (const JsonValue& a : t->elements("an array of angles in degrees", 1, 360)) {
        e.turned_about_gravity_rad.push_back(a.number_in(-360.0, 360.0, "an angle from -360 to 360 degrees") * (3.14159265358979323846 / 180.0));
      }
      if (!v.has("within")) v.fail_with("missing key \"within\": how far the turned scenes' measures may spread");
    }
    if (const auto w = v.find("within")) {
      e.within = w->non_negative("the largest spread of the turned scenes' measures");
      if (!v.has("turned_about_gravity_deg")) w->fail_with("\"within\" is the spread over \"turned_about_gravity_deg\": add the angles");
    }
    if (v.has("tolerance") || v.has("tolerance_m") || v.has("tolerance_n") || v.has("tolerance_rad")) v.fail_with("a quantity's bounds are \"at_least\" and \"at_most\"; remove the tolerance");
    if (v.has("before_clamp")) v.at("before_clamp", "").fail_with("\"before_clamp\" is for friction_cone");
    return e;
  }
  if (const auto g = v.find("grasp_quality")) return read_grasp_expectation(c, v, *g, e);
  for (const char* key : {"axis", "statistic", "at_least", "at_most", "between_s", "turned_about_gravity_deg", "within"}) {
    if (v.has(key)) v.at(key, "").fail_with(std::string("\"") + key + "\" is for quantity expectations only");
  }
  if (const auto s = v.find("friction_cone")) {
    e.kind = Expectation::Kind::friction_cone;
    e.subject = read_subject(c, *s, true);
    e.tolerance = 1e-9;
    e.tolerance_n = 1e-9;
    if (const auto t = v.find("tolerance")) e.tolerance = t->number_in(0.0, 1.0, "a relative tolerance from 0 to 1");
    if (const auto t = v.find("tolerance_n")) e.tolerance_n = t->number_in(0.0, 1.0, "a force from 0 to 1 N");
    if (const auto b = v.find("before_clamp")) e.before_clamp = b->boolean();
    if (v.has("tolerance_m")) v.at("tolerance_m", "").fail_with("the cone's tolerance is relative: use \"tolerance\"");
    if (v.has("tolerance_rad")) v.at("tolerance_rad", "").fail_with("\"tolerance_rad\" is for held and slipped");
    return e;
  }
  if (const auto s = v.find("no_penetration")) {
    e.kind = Expectation::Kind::no_penetration;
    e.subject = read_subject(c, *s, true);
    e.tolerance = 1e-6;
    if (v.has("tolerance_rad")) v.at("tolerance_rad", "").fail_with("\"tolerance_rad\" is for held and slipped");
  } else {
    const bool held = v.has("held");
    e.kind = held ? Expectation::Kind::held : Expectation::Kind::slipped;
    e.subject = read_subject(c, held ? v.at("held", "") : v.at("slipped", ""), false);
    if (!v.has("over_s")) v.fail_with(std::string("missing key \"over_s\": the interval the object is ") + (held ? "held" : "slipping"));
    e.tolerance = held ? 1e-4 : 1e-3;
    e.tolerance_rad = held ? 0.01 : 0.1;
    if (const auto t = v.find("tolerance_rad")) e.tolerance_rad = t->number_in(0.0, 3.14159, "an angle from 0 to pi rad");
  }
  if (v.has("tolerance_n")) v.at("tolerance_n", "").fail_with("\"tolerance_n\" is for friction_cone");
  if (v.has("before_clamp")) v.at("before_clamp", "").fail_with("\"before_clamp\" is for friction_cone");
  if (const auto t = v.find("tolerance_m")) e.tolerance = t->number_in(0.0, 1.0, "a distance from 0 to 1 m");
  if (v.has("tolerance")) v.at("tolerance", "").fail_with("this tolerance is a distance: use \"tolerance_m\"");
  return e;
}

}  // namespace

void read_wrenches(Context& c, const JsonValue& v) {
  for (const JsonValue& w : v.elements("an array of scheduled forces", 0, 10000)) {
    w.expect_keys({"object", "start_s", "end_s", "force_n", "torque_n_m", "point_m", "ramp"});
    ScheduledWrench s;
    s.object = read_object_name(c, w.at("object", "the name of a dynamic object"), true);
    s.start_s = w.at("start_s", "when the force starts, s").non_negative("a time in seconds");
    const JsonValue end = w.at("end_s", "when the force ends, s");
    s.end_s = end.non_negative("a time in seconds");
    if (!(s.end_s > s.start_s)) end.fail("an end after start_s");
    if (const auto f = w.find("force_n")) s.force_n = f->vec3("a force in newtons, world frame");
    if (const auto t = w.find("torque_n_m")) s.torque_n_m = t->vec3("a torque in N m, world frame");
    if (const auto p = w.find("point_m")) s.point_m = p->vec3("a point of the object's frame, metres");
    if (!w.has("force_n") && !w.has("torque_n_m")) w.fail_with("missing key \"force_n\" or \"torque_n_m\"");
    if (const auto r = w.find("ramp")) {
      for (const JsonValue& k : r->elements("an array of keyframes {\"t_s\", \"scale\"}", 1, 100000)) {
        k.expect_keys({"t_s", "scale"});
        const JsonValue t = k.at("t_s", "the keyframe's time in the scene, s");
        const RampKey key{t.non_negative("a time in seconds"), k.at("scale", "the magnitude's factor").number("a factor")};
        if (!s.ramp.empty() && !(key.t_s > s.ramp.back().t_s)) t.fail("a time after the previous keyframe's");
        s.ramp.push_back(key);
      }
    }
    c.scene.wrenches.push_back(s);
  }
}

void read_camera(Context& c, const JsonValue& v) {
  v.expect_keys({"position_m", "target_m", "up", "field_of_view_deg"});
  Camera& cam = c.scene.camera;
  cam.given = true;
  if (const auto x = v.find("position_m")) cam.position_m = x->vec3("the camera position in metres");
  if (const auto x = v.find("target_m")) cam.target_m = x->vec3("the point looked at, metres");
  if (const auto x = v.find("up")) cam.up = x->vec3("the up direction");
  if (const auto x = v.find("field_of_view_deg")) cam.field_of_view_deg = x->number_in(1.0, 170.0, "a vertical field of view from 1 to 170 degrees");
  if (!(glm::length(cam.target_m - cam.position_m) > 1e-6)) v.fail_with("the camera sits on its target: move it away");
  if (!(glm::length(glm::cross(cam.up, cam.target_m - cam.position_m)) > 1e-9)) v.fail_with("\"up\" is along the viewing direction");
}

// "grasp_quality": ["ball", ...], the objects whose grasp quality is recorded
void read_grasp_quality(Context& c, const JsonValue& v) {
  for (const JsonValue& n : v.elements("an array of object names [\"ball\", ...]", 0, 1000)) {
    const std::uint32_t o = read_object_name(c, n, false);
    std::vector<std::uint32_t>& list = c.scene.outputs.grasp_quality;
    if (std::find(list.begin(), list.end(), o) != list.end()) n.fail_with("this object's grasp quality is recorded already: remove one");
    list.push_back(o);
  }
}

void read_outputs(Context& c, const JsonValue& v) {
  v.expect_keys({"log_every", "frame_rate_hz", "contacts", "grasp_quality", "grasp_quality_edges", "grasp_quality_every"});
  if (const auto x = v.find("grasp_quality")) read_grasp_quality(c, *x);
  if (const auto x = v.find("grasp_quality_edges")) c.scene.outputs.grasp_quality_edges = x->integer_in(3, 64, "a friction cone's edges, 3 to 64 (8 is usual)");
  if (const auto x = v.find("grasp_quality_every")) c.scene.outputs.grasp_quality_every = x->integer_in(1, 1000000, "an evaluation every 1 or more rows");
  if ((v.has("grasp_quality_edges") || v.has("grasp_quality_every")) && !v.has("grasp_quality")) {
    v.fail_with("\"grasp_quality_edges\" and \"grasp_quality_every\" set the grasp quality: name its objects in \"grasp_quality\"");
  }
  if (const auto x = v.find("log_every")) c.scene.outputs.log_every = x->integer_in(1, 1000000, "a row every 1 or more ticks");
  if (const auto x = v.find("frame_rate_hz")) c.scene.outputs.frame_rate_hz = x->number_in(1.0, 1000.0, "a frame rate from 1 to 1000 Hz");
  if (const auto x = v.find("contacts")) read_recorded_contacts(c, *x);
}

void read_expectations(Context& c, const JsonValue& v) {
  for (const JsonValue& e : v.elements("an array of expectations", 0, 10000)) c.scene.expectations.push_back(read_expectation(c, e));
}

std::uint64_t read_expect_hash(const JsonValue& v) {
  const auto hash = v.is_string() ? parse_state_hash(v.raw().get<std::string>()) : std::nullopt;
  if (!hash) {
    v.fail("16 lower-case hex digits, the state_hash of summary.json (graspsim check --update-hashes writes it)");
  }
  return *hash;
}

}  // namespace graspsim::scenes::loader
