#include "overlay.hpp"

#include <algorithm>
#include <cstdio>

#include "../cli/font.hpp"

namespace sdfmarch::viewer {

namespace {
std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}
}  // namespace

void drawPanel(const std::vector<PanelLine>& lines, int scale, PanelImage& out) {
    const int lineH = (cli::kGlyphH + 3) * scale;
    int w = 0;
    for (const PanelLine& l : lines) w = std::max(w, cli::textWidth(l.text, scale));
    out.width = lines.empty() ? 0 : w + 2 * kPanelPad * scale;
    out.height = lines.empty() ? 0 : int(lines.size()) * lineH + 2 * kPanelPad * scale - 3 * scale;
    out.rgba.assign(std::size_t(out.width) * std::size_t(out.height) * 4, 0);
    for (std::size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 170;  // translucent black
    for (std::size_t k = 0; k < lines.size(); ++k)
        cli::drawText(out.rgba.data(), out.width, out.height, kPanelPad * scale, kPanelPad * scale + int(k) * lineH,
                      lines[k].text, scale, lines[k].ink, 0, out.width);
}

std::vector<PanelLine> overlayLines(const Frame& f, double fps, const std::string& message, const std::string& error) {
    std::vector<PanelLine> v;
    const RenderStats& st = f.stats;
    const RenderSettings& s = f.state.settings;
    const RenderOptions& o = f.state.options;
    double total = 0;
    for (int k = 0; k < StageCount; ++k) total += st.samplesPerPixel(k);
    v.push_back({(fps < 0 ? std::string("idle") : fmt("%.1f fps", fps)) + fmt("  %.1f ms/frame", f.ms) + "  " + std::to_string(f.width) + "x" +
                 std::to_string(f.height) + (f.scale > 1 ? " (moving: 1/" + std::to_string(f.scale) + ")" : "")});
    v.push_back({"steps/px " + fmt("%.2f", st.stepsPerPixel()) + "  samples/px " + fmt("%.2f", total)});
    std::string per = "  primary " + fmt("%.2f", st.samplesPerPixel(StagePrimary)) + " normal " +
                      fmt("%.2f", st.samplesPerPixel(StageNormal)) + " shadow " +
                      fmt("%.2f", st.samplesPerPixel(StageShadow)) + " ao " + fmt("%.2f", st.samplesPerPixel(StageAO));
    v.push_back({per});
    v.push_back({std::string(isaName(st.isa)) + "  " + std::to_string(st.lanes) + (st.lanes == 1 ? " lane  " : " lanes  ") +
                 std::to_string(st.threads) + (st.threads == 1 ? " thread  " : " threads  ") + packetModeName(o.packets) +
                 " packets"});
    std::string stages = stagesText(s.stages);
    v.push_back({f.scene.name() + "  view " + viewName(s.view) + "  normals " + normalMethodName(s.normals) + "  march " +
                 marchModeName(s.march)});
    v.push_back({"stages " + stages});
    if (!message.empty()) v.push_back({message, {255, 230, 120}});
    if (!error.empty()) v.push_back({error, {255, 90, 90}});
    v.push_back({"H: help  O: overlay", {170, 170, 170}});
    return v;
}

void blendPanel(const PanelImage& panel, int x, int y, uint8_t* rgba, int width, int height) {
    for (int py = 0; py < panel.height; ++py) {
        const int iy = y + py;
        if (iy < 0 || iy >= height) continue;
        for (int px = 0; px < panel.width; ++px) {
            const int ix = x + px;
            if (ix < 0 || ix >= width) continue;
            const uint8_t* s = &panel.rgba[(std::size_t(py) * std::size_t(panel.width) + std::size_t(px)) * 4];
            uint8_t* d = rgba + (std::size_t(iy) * std::size_t(width) + std::size_t(ix)) * 4;
            const int a = s[3];
            for (int c = 0; c < 3; ++c) d[c] = uint8_t((s[c] * a + d[c] * (255 - a) + 127) / 255);
        }
    }
}

}  // namespace sdfmarch::viewer
