#include "view/overlay.hpp"

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <cmath>

namespace gridsph::view {
namespace {
ImU32 rgb(const std::array<uint8_t, 3>& c) { return IM_COL32(c[0], c[1], c[2], 255); }
}  // namespace

Overlay::Overlay(GLFWwindow* win) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini in the working folder
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGuiStyle& st = ImGui::GetStyle();
  st.WindowRounding = 0;
  st.WindowBorderSize = 0;
  st.Colors[ImGuiCol_WindowBg] = ImVec4(0.08f, 0.08f, 0.09f, 1.0f);
  // window.cpp forwards the events. A headless picture has no window: no platform backend, and
  // build() gives ImGui what the GLFW one would for an unfocused window (the screenshot's case).
  glfw_ = win != nullptr;
  if (glfw_) ImGui_ImplGlfw_InitForOpenGL(win, false);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

Overlay::~Overlay() {
  ImGui_ImplOpenGL3_Shutdown();
  if (glfw_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

bool Overlay::wants_mouse() const { return ImGui::GetIO().WantCaptureMouse; }

void Overlay::build(const OverlayInfo& in, ReplayControls* rc, int w, int h) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  if (glfw_) {
    ImGui_ImplGlfw_NewFrame();
  } else {
    io.DisplayFramebufferScale = ImVec2(1, 1);
    io.DeltaTime = 1.0f / 60.0f;
  }
  // The picture is drawn into a target of w x h; with a window of another size (HiDPI), the
  // panel still covers the last kPanelWidth pixels of it.
  io.DisplaySize = ImVec2(float(w) / io.DisplayFramebufferScale.x, float(h) / io.DisplayFramebufferScale.y);
  ImGui::NewFrame();
  const float pw = float(kPanelWidth) / io.DisplayFramebufferScale.x;
  ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - pw, 0));
  ImGui::SetNextWindowSize(ImVec2(pw, io.DisplaySize.y));
  ImGui::Begin("gridsph", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoScrollbar);
  ImGui::TextUnformatted(in.title.c_str());
  ImGui::Separator();
  ImGui::Text("t = %.5f s", in.t);
  if (in.step >= 0) ImGui::Text("step %lld", in.step);
  if (in.steps_per_s >= 0) ImGui::Text("%.0f steps/s", in.steps_per_s);
  if (!in.frame_text.empty()) ImGui::TextUnformatted(in.frame_text.c_str());
  ImGui::Text("particles %zu", in.particles);
  ImGui::Text("lost %lld", in.lost);
  if (in.fps > 0) ImGui::Text("%.1f frames/s", in.fps);
  if (!in.status.empty()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", in.status.c_str());
  ImGui::Separator();
  ImGui::TextUnformatted(field_label(in.field));

  // colour bar: hi at the top, lo at the bottom, ticks at the right
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float bar_w = 24, bar_h = std::max(80.0f, std::min(300.0f, io.DisplaySize.y - p0.y - 230));
  const float x0 = p0.x + 4, y0 = p0.y + 8;
  const int slabs = 128;
  for (int i = 0; i < slabs; ++i) {
    const double u = (i + 0.5) / slabs;
    const auto c = kViridis[size_t(std::min(255, int(std::floor(256 * u))))];
    const float ya = y0 + bar_h * float(slabs - 1 - i) / slabs, yb = y0 + bar_h * float(slabs - i) / slabs;
    dl->AddRectFilled(ImVec2(x0, ya), ImVec2(x0 + bar_w, yb + 0.5f), rgb(c));
  }
  dl->AddRect(ImVec2(x0, y0), ImVec2(x0 + bar_w, y0 + bar_h), IM_COL32(200, 200, 200, 255));
  for (double v : bar_ticks(in.range)) {
    const float y = y0 + bar_h * float(1 - (v - in.range.lo) / (in.range.hi - in.range.lo));
    dl->AddLine(ImVec2(x0 + bar_w, y), ImVec2(x0 + bar_w + 5, y), IM_COL32(220, 220, 220, 255));
    const std::string label = fmt::format("{:.4g}", v);
    dl->AddText(ImVec2(x0 + bar_w + 8, y - ImGui::GetTextLineHeight() * 0.5f), IM_COL32(230, 230, 230, 255),
                label.c_str());
  }
  ImGui::Dummy(ImVec2(pw - 16, bar_h + 16));
  ImGui::Text("range %.4g .. %.4g", in.range.lo, in.range.hi);
  ImGui::Text("boundary %s", in.show_boundary ? "shown" : "hidden");

  if (rc) {
    ImGui::Separator();
    ImGui::PushItemWidth(pw - 16);
    double t = rc->t;
    if (ImGui::SliderScalar("##t", ImGuiDataType_Double, &t, &rc->t_first, &rc->t_last, "t %.4f s")) {
      rc->t = t;
      rc->seek = true;
    }
    if (ImGui::Button("<")) rc->step_back = true;
    ImGui::SameLine();
    if (ImGui::Button(rc->playing ? "pause" : "play")) rc->playing = !rc->playing;
    ImGui::SameLine();
    if (ImGui::Button(">")) rc->step_forward = true;
    const double lo = 0.001, hi = 10;
    ImGui::SliderScalar("##speed", ImGuiDataType_Double, &rc->speed, &lo, &hi, "speed %.3gx",
                        ImGuiSliderFlags_Logarithmic);
    ImGui::PopItemWidth();
  }
  ImGui::Separator();
  ImGui::TextDisabled("space pause  s step\nc colour  b boundary\nr reset view  p PNG\nq/Esc quit\ndrag %s, wheel zoom",
                      "pan/orbit");
  ImGui::End();
  ImGui::Render();
}

void Overlay::render() { ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData()); }

}  // namespace gridsph::view
