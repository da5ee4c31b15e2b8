// The viewer's input model without a window: recorded events parse back to themselves, and each
// control moves the camera, light or settings as its help says and nothing else.
#include <gtest/gtest.h>

#include <cmath>

#include "view/input_events.h"
#include "view/view_controller.h"

namespace vkvol::cli::view {
namespace {

using Type = InputEvent::Type;

InputEvent press(double x, double y, Button b = Button::Left, bool shift = false) {
  InputEvent e;
  e.type = Type::Press;
  e.button = b;
  e.shift = shift;
  e.x = x;
  e.y = y;
  return e;
}
InputEvent move(double x, double y) {
  InputEvent e;
  e.type = Type::Move;
  e.x = x;
  e.y = y;
  return e;
}
InputEvent release(Button b = Button::Left) {
  InputEvent e;
  e.type = Type::Release;
  e.button = b;
  return e;
}
InputEvent key(const std::string& k) {
  InputEvent e;
  e.type = Type::Key;
  e.key = k;
  return e;
}

ViewState start_state() {
  ViewState s;
  s.tf.points = {{0.0, {1.0, 0.0, 0.0}, 0.0, std::nullopt},
                 {0.5, {0.0, 1.0, 0.0}, 0.5, std::nullopt},
                 {1.0, {0.0, 0.0, 1.0}, 1.0, glm::dvec3(0.2)}};
  s.camera.position = {0.0, 0.0, 4.0};
  s.camera.target = {0.0, 0.0, 0.0};
  s.camera.up = {0.0, 1.0, 0.0};
  Light l;
  l.direction = glm::normalize(glm::dvec3(0.3, -1.0, -0.2));
  s.lights = {l};
  s.settings.width = 200;
  s.settings.height = 100;
  s.settings.slices = 100;
  s.settings.technique = Technique::HalfAngle;
  return s;
}

ViewController controller(ViewState s = start_state(), bool oriented = false) {
  auto for_view = [](View v, const Camera& c) -> Result<Camera> {
    Camera out = c;
    out.position = c.target + glm::dvec3(v == View::PlusX ? 5.0 : -5.0, 0.0, 0.0);
    return out;
  };
  auto preset = [](const std::string& name) -> Result<TransferFunction> {
    if (name != "grey") return make_error(ErrorCode::InvalidArgument, "unknown preset '" + name + "'");
    TransferFunction tf;
    tf.points = {{0.0, glm::dvec3(0.5), 0.0, std::nullopt}, {1.0, glm::dvec3(0.5), 0.3, std::nullopt}};
    return tf;
  };
  return ViewController(std::move(s), for_view, [](const Camera& c, double) { return c; }, oriented, preset);
}

void drag(ViewController& c, double dx, double dy, Button b = Button::Left, bool shift = false) {
  c.apply(press(50, 50, b, shift));
  c.apply(move(50 + dx / 2, 50 + dy / 2));
  c.apply(move(50 + dx, 50 + dy));
  c.apply(release(b));
}

TEST(ViewEvents, RecordingParsesBackToItself) {
  std::vector<InputEvent> events = {press(1, 2, Button::Right), move(3.5, 4), release(Button::Right),
                                    press(5, 6, Button::Left, true), key("+"), key("s")};
  InputEvent scroll;
  scroll.type = Type::Scroll;
  scroll.scroll = -1.5;
  events.push_back(scroll);
  InputEvent resize;
  resize.type = Type::Resize;
  resize.width = 320;
  resize.height = 200;
  events.push_back(resize);
  InputEvent edit;
  edit.type = Type::Edit;
  edit.what = "tf-point";
  edit.index = 2;
  edit.value = 0.25;
  edit.alpha = 0.125;
  events.push_back(edit);
  edit = InputEvent{};
  edit.type = Type::Edit;
  edit.what = "light-color";
  edit.color = {0.1, 0.2, 0.3};
  events.push_back(edit);
  edit = InputEvent{};
  edit.type = Type::Edit;
  edit.what = "tf-save";
  edit.name = "my tf.json";
  events.push_back(edit);
  for (Type t : {Type::Minimize, Type::Restore, Type::Close}) {
    InputEvent e;
    e.type = t;
    events.push_back(e);
  }
  for (std::size_t i = 0; i < events.size(); ++i) events[i].t_ms = double(i / 2) * 16.5;
  auto parsed = parse_events(events_json(events), "rec.json");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(*parsed, events);
}

// Every edit kind writes the fields it reads and parses back to itself.
TEST(ViewEvents, EveryEditKindRoundTrips) {
  std::vector<InputEvent> events;
  for (const char* what : edit_kinds()) {
    InputEvent e;
    e.type = Type::Edit;
    e.what = what;
    e.name = "x";  // the kinds that read a name need one
    events.push_back(e);
  }
  auto parsed = parse_events(events_json(events), "edits.json");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message << "\n" << events_json(events);
  ASSERT_EQ(parsed->size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) EXPECT_EQ((*parsed)[i].what, events[i].what);
}

TEST(ViewEvents, ErrorsNameTheEventAndTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"events": [{"t": 0, "type": "wiggle"}]})", "event 0: unknown type \"wiggle\""},
      {R"({"events": [{"t": 5, "type": "close"}, {"t": 1, "type": "close"}]})", "event 1: \"t\""},
      {R"({"events": [{"t": 0, "type": "move", "x": 1}]})", "event 0: \"y\" must be a finite number"},
      {R"({"events": [{"t": 0, "type": "press", "x": 1, "y": 1, "button": "fourth"}]})", "\"button\" must be"},
      {R"({"events": [{"t": 0, "type": "key", "key": "F13"}]})", "unknown key \"F13\""},
      {R"({"events": [{"t": 0, "type": "resize", "width": 0, "height": 10}]})", "\"width\" and \"height\""},
      {R"({"events": [{"t": 0, "type": "close", "colour": 1}]})", "unknown key \"colour\""},
      {R"({"events": [{"t": 0, "type": "edit", "what": "tf-wiggle"}]})", "unknown edit \"tf-wiggle\""},
      {R"({"events": [{"t": 0, "type": "edit", "what": "tf-point", "index": 1, "value": 2}]})", "\"alpha\""},
      {R"({"events": [{"t": 0, "type": "edit", "what": "tf-remove", "index": -1}]})", "\"index\""},
      {R"({"events": [{"t": 0, "type": "edit", "what": "light-color", "color": [1, 2]}]})", "\"color\""},
      {R"({"events": [{"t": 0, "type": "edit", "what": "tf-preset"}]})", "\"name\""},
      {R"({"events": {}})", "\"events\" array"},
      {R"({"events": [)", "not JSON"},
  };
  for (const auto& [text, expected] : cases) {
    auto parsed = parse_events(text, "rec.json");
    ASSERT_FALSE(parsed.ok()) << text;
    EXPECT_NE(parsed.error().message.find("rec.json"), std::string::npos) << parsed.error().message;
    EXPECT_NE(parsed.error().message.find(expected), std::string::npos) << parsed.error().message;
  }
}

// Left-drag right by the window's width turns the eye half way round the target, to its far side;
// the distance, the target and the light stay.
TEST(ViewController, LeftDragOrbitsAboutTheTarget) {
  auto c = controller();
  const ViewState before = c.state();
  drag(c, 50.0, 0.0);  // a quarter of the width: 45 degrees
  const Camera& cam = c.state().camera;
  EXPECT_NEAR(glm::length(cam.position - cam.target), 4.0, 1e-12);
  EXPECT_EQ(cam.target, before.camera.target);
  EXPECT_LT(cam.position.x, -1.0) << "dragging right turns the volume right: the eye goes left";
  EXPECT_NEAR(std::acos(glm::dot(glm::normalize(cam.position), glm::dvec3(0, 0, 1))), M_PI / 4, 1e-9);
  EXPECT_EQ(c.state().lights, before.lights);
  drag(c, 150.0, 0.0);
  EXPECT_NEAR(c.state().camera.position.z, -4.0, 1e-9);

  auto tilt = controller();
  drag(tilt, 0.0, 50.0);
  EXPECT_GT(tilt.state().camera.position.y, 1.0) << "dragging down: the eye goes up";
  EXPECT_NEAR(glm::dot(tilt.state().camera.up, glm::normalize(tilt.state().camera.target - tilt.state().camera.position)),
              0.0, 1e-12);
}

TEST(ViewController, ShiftDragTurnsTheLightNotTheCamera) {
  auto c = controller();
  const ViewState before = c.state();
  drag(c, 100.0, 0.0, Button::Left, true);  // half the width: 90 degrees about the view's up
  EXPECT_EQ(c.state().camera, before.camera);
  const glm::dvec3 d0 = before.lights[0].direction, d1 = c.state().lights[0].direction;
  EXPECT_NEAR(glm::length(d1), 1.0, 1e-12);
  EXPECT_NEAR(d1.y, d0.y, 1e-12) << "about the up axis";
  EXPECT_NEAR(d1.x * d0.x + d1.z * d0.z, 0.0, 1e-12) << "a quarter turn";

  // A point light moves in the image plane, by the world size of the pixels dragged.
  ViewState point = start_state();
  point.lights[0].type = LightType::Point;
  point.lights[0].position = {0.0, 2.0, 0.0};
  auto p = controller(point);
  drag(p, 10.0, 0.0, Button::Left, true);
  const double per_pixel = 2.0 * 4.0 * std::tan(glm::radians(30.0) / 2.0) / 100.0;
  EXPECT_NEAR(p.state().lights[0].position.x, 10.0 * per_pixel, 1e-12);
  EXPECT_NEAR(p.state().lights[0].position.y, 2.0, 1e-12);
}

TEST(ViewController, PanAndZoom) {
  auto c = controller();
  drag(c, 20.0, 0.0, Button::Middle);
  const double per_pixel = 2.0 * 4.0 * std::tan(glm::radians(30.0) / 2.0) / 100.0;
  EXPECT_NEAR(c.state().camera.target.x, -20.0 * per_pixel, 1e-12) << "the volume follows the cursor";
  EXPECT_NEAR(c.state().camera.position.x, c.state().camera.target.x, 1e-12);

  auto z = controller();
  InputEvent wheel;
  wheel.type = Type::Scroll;
  wheel.scroll = 2.0;
  z.apply(wheel);
  EXPECT_NEAR(z.state().camera.position.z, 4.0 * 0.81, 1e-12) << "two steps in";
  drag(z, 0.0, 50.0, Button::Right);
  EXPECT_NEAR(z.state().camera.position.z, 4.0 * 0.81 * std::exp(1.0), 1e-9) << "right-drag down zooms out";

  ViewState ortho = start_state();
  ortho.camera.projection = Projection::Orthographic;
  ortho.camera.ortho_height = 3.0;
  auto o = controller(ortho);
  o.apply(wheel);
  EXPECT_NEAR(o.state().camera.ortho_height, 3.0 * 0.81, 1e-12);
  EXPECT_EQ(o.state().camera.position, ortho.camera.position);
}

TEST(ViewController, Keys) {
  auto c = controller();
  EXPECT_TRUE(c.apply(key("+")).changed);
  EXPECT_EQ(c.state().settings.slices, 125);
  c.apply(key("-"));
  c.apply(key("-"));
  EXPECT_EQ(c.state().settings.slices, 80);
  for (int k = 0; k < 40; ++k) c.apply(key("-"));
  EXPECT_EQ(c.state().settings.slices, ViewController::kMinSlices);

  std::vector<Technique> seen;
  for (int k = 0; k < 4; ++k) {
    c.apply(key("t"));
    seen.push_back(c.state().settings.technique);
  }
  EXPECT_EQ(seen, (std::vector<Technique>{Technique::Translucent, Technique::ViewAligned, Technique::AxisAligned,
                                          Technique::HalfAngle}));
  ViewState unlit = start_state();
  unlit.lights.clear();
  unlit.settings.technique = Technique::AxisAligned;
  auto u = controller(unlit);
  u.apply(key("t"));
  ASSERT_EQ(u.state().lights.size(), 1u) << "a lit technique gets the default key light";
  EXPECT_EQ(u.state().lights[0], camera_key_light());

  std::vector<Precision> precisions;
  for (int k = 0; k < 4; ++k) {
    c.apply(key("p"));
    precisions.push_back(c.state().settings.precision);
  }
  EXPECT_EQ(precisions.back(), start_state().settings.precision) << "the cycle comes back";

  c.apply(key("2"));
  EXPECT_EQ(c.state().camera.position.x, -5.0) << "key 2: the -x side";
  EXPECT_EQ(view_for_key(1, true), View::Anterior);
  EXPECT_EQ(view_for_key(6, false), View::MinusZ);

  InputEvent resize;
  resize.type = Type::Resize;
  resize.width = 300;
  resize.height = 150;
  c.apply(resize);
  drag(c, 30.0, 10.0);
  EXPECT_TRUE(c.apply(key("r")).changed);
  ViewState reset = start_state();
  reset.settings.width = 300;
  reset.settings.height = 150;
  EXPECT_EQ(c.state(), reset) << "reset keeps the window's size";
  EXPECT_FALSE(c.apply(key("r")).changed);

  EXPECT_TRUE(c.apply(key("s")).screenshot);
  EXPECT_TRUE(c.apply(key("q")).quit);
  EXPECT_TRUE(c.apply(key("h")).toggle_panel);
  InputEvent close;
  close.type = Type::Close;
  EXPECT_TRUE(c.apply(close).quit);
}

InputEvent edit(const std::string& what, int index = 0, double value = 0.0, double alpha = 0.0,
                glm::dvec3 color = glm::dvec3(0.0), std::string name = "") {
  InputEvent e;
  e.type = Type::Edit;
  e.what = what;
  e.index = index;
  e.value = value;
  e.alpha = alpha;
  e.color = color;
  e.name = std::move(name);
  return e;
}

// Each panel edit changes what it names; an edit that cannot apply leaves the state and says why.
TEST(ViewController, PanelEdits) {
  auto c = controller();
  const ViewState before = c.state();
  EXPECT_TRUE(c.apply(edit("tf-point", 1, 0.7, 0.25)).changed);
  EXPECT_EQ(c.state().tf.points[1].value, 0.7);
  EXPECT_EQ(c.state().tf.points[1].alpha, 0.25);
  c.apply(edit("tf-point", 1, 5.0, 2.0));
  EXPECT_EQ(c.state().tf.points[1].value, 1.0) << "a point stays between its neighbours";
  EXPECT_EQ(c.state().tf.points[1].alpha, 1.0);

  auto a = controller();
  a.apply(edit("tf-add", 0, 0.75, 0.4));
  ASSERT_EQ(a.state().tf.points.size(), 4u);
  EXPECT_EQ(a.state().tf.points[2].value, 0.75);
  EXPECT_EQ(a.state().tf.points[2].color, glm::dvec3(0.0, 0.5, 0.5)) << "the colour the function had there";
  ASSERT_TRUE(a.state().tf.points[2].transport.has_value());
  EXPECT_NEAR(a.state().tf.points[2].transport->x, 0.5 * 0.5 + 0.5 * 0.2, 1e-12);
  a.apply(edit("tf-color", 0, 0, 0, {0.5, 2.0, -1.0}));
  EXPECT_EQ(a.state().tf.points[0].color, glm::dvec3(0.5, 1.0, 0.0));
  EXPECT_TRUE(a.apply(edit("tf-remove", 2)).changed);
  EXPECT_EQ(a.state().tf.points.size(), 3u);
  EXPECT_EQ(a.state().tf.points[2], before.tf.points[2]);
  a.apply(edit("tf-remove", 0));
  const auto refused = a.apply(edit("tf-remove", 0));
  EXPECT_FALSE(refused.changed);
  EXPECT_NE(refused.refused.find("at least two points"), std::string::npos) << refused.refused;
  const auto no_point = a.apply(edit("tf-point", 7, 0.1, 0.1));
  EXPECT_FALSE(no_point.changed);
  EXPECT_NE(no_point.refused.find("no control point 7"), std::string::npos) << no_point.refused;

  auto p = controller();
  EXPECT_TRUE(p.apply(edit("tf-preset", 0, 0, 0, {}, "grey")).changed);
  EXPECT_EQ(p.state().tf.points.size(), 2u);
  EXPECT_NE(p.apply(edit("tf-preset", 0, 0, 0, {}, "plaid")).refused.find("unknown preset"), std::string::npos);
  const auto save = p.apply(edit("tf-save", 0, 0, 0, {}, "out.json"));
  EXPECT_FALSE(save.changed);
  EXPECT_EQ(save.save_tf, std::optional<std::string>("out.json"));

  auto l = controller();
  l.apply(edit("light-color", 0, 0, 0, {0.1, 0.2, 0.3}));
  l.apply(edit("light-intensity", 0, 7.5));
  l.apply(edit("phase-g", 0, 1.5));
  l.apply(edit("surface-weight", 0, 0.4));
  l.apply(edit("blur-angle", 0, 30.0));
  EXPECT_EQ(l.state().lights[0].color, glm::dvec3(0.1, 0.2, 0.3));
  EXPECT_EQ(l.state().lights[0].intensity, 7.5);
  EXPECT_EQ(l.state().settings.phase_g, 0.99);
  EXPECT_EQ(l.state().tf.surface.weight, 0.4);
  EXPECT_EQ(l.state().tf.indirect.blur_angle_deg, 30.0);
  l.apply(edit("tf-transport", 1, 0, 0, {0.9, 0.5, 1.5}));
  EXPECT_EQ(l.state().tf.points[1].transport, std::optional<glm::dvec3>(glm::dvec3(0.9, 0.5, 1.0)));
  EXPECT_TRUE(l.apply(edit("indirect-model", 0, 0, 0, {}, "physical")).changed);
  EXPECT_EQ(l.state().tf.indirect.model, IndirectModel::Physical);
  EXPECT_EQ(l.state().tf.indirect.blur_angle_deg, 0.0) << "the physical model takes no hand-set blur";
  EXPECT_FALSE(l.apply(edit("blur-angle", 0, 30.0)).changed);
  EXPECT_FALSE(l.apply(edit("indirect-model", 0, 0, 0, {}, "magic")).changed);

  // A clip plane through the target keeps the far side: the eye's half is cut away.
  auto k = controller();
  k.apply(edit("clip-add"));
  ASSERT_EQ(k.state().settings.clip_planes.size(), 1u);
  const ClipPlane plane = k.state().settings.clip_planes[0];
  EXPECT_LT(plane.distance(k.state().camera.position), 0.0);
  EXPECT_GT(plane.distance(glm::dvec3(0.0, 0.0, -1.0)), 0.0);
  EXPECT_EQ(plane.distance(k.state().camera.target), 0.0);
  k.apply(edit("clip-offset", 0, 0.5));
  EXPECT_EQ(k.state().settings.clip_planes[0].offset, 0.5);
  EXPECT_FALSE(k.apply(edit("clip-offset", 3, 0.5)).changed);
  k.apply(edit("clip-remove", 0));
  EXPECT_TRUE(k.state().settings.clip_planes.empty());
  for (int i = 0; i < RenderSettings::kMaxClipPlanes; ++i) k.apply(edit("clip-add"));
  EXPECT_FALSE(k.apply(edit("clip-add")).changed);
}

TEST(ViewController, MovesWithoutAButtonChangeNothing) {
  auto c = controller();
  EXPECT_FALSE(c.apply(move(10, 10)).changed);
  EXPECT_FALSE(c.apply(move(80, 30)).changed);
  c.apply(press(80, 30));
  EXPECT_FALSE(c.apply(move(80, 30)).changed) << "no motion";
  EXPECT_TRUE(c.apply(move(81, 30)).changed);
  c.apply(release());
  EXPECT_FALSE(c.apply(move(10, 10)).changed);
}

}  // namespace
}  // namespace vkvol::cli::view
