#include "chart.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <sstream>

namespace vkvol::cli {
namespace {

// 5x7 capitals, digits and the punctuation chart labels use; '#' is ink.
struct Glyph {
  char c;
  std::array<const char*, 7> rows;
};
constexpr Glyph kFont[] = {
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", "#...#", ".#.#.", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {';', {".....", ".##..", ".##..", ".....", ".##..", "..#..", ".#..."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'[', {".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."}},
    {']', {".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'#', {".#.#.", ".#.#.", "#####", ".#.#.", "#####", ".#.#.", ".#.#."}},
    {'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
    {'\'', {"..#..", "..#..", ".#...", ".....", ".....", ".....", "....."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
};
constexpr int kGlyphAdvance = 6;  // 5 columns of ink and one of space

const Glyph& glyph(char c) {
  const char upper = char(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : kFont)
    if (g.c == upper) return g;
  for (const Glyph& g : kFont)
    if (g.c == '?') return g;
  return kFont[0];
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(5);
  s << v;
  return s.str();
}

std::string hex(glm::dvec3 c) {
  static const char* digits = "0123456789abcdef";
  std::string s = "#";
  for (int i = 0; i < 3; ++i) {
    const int b = int(std::lround(std::clamp(c[i], 0.0, 1.0) * 255.0));
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

}  // namespace

std::string svg_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

namespace {

double srgb_decode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

double segment_distance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// An opaque sRGB canvas that shapes are blended onto (in display space, as SVG viewers do).
struct Canvas {
  int width, height;
  std::vector<glm::dvec3> pixels;
  void blend(int x, int y, glm::dvec3 colour, double coverage) {
    if (x < 0 || y < 0 || x >= width || y >= height || !(coverage > 0.0)) return;
    glm::dvec3& p = pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    p += (colour - p) * std::min(coverage, 1.0);
  }
};

}  // namespace

void Chart::rect(double x, double y, double w, double h, glm::dvec3 fill, double opacity) {
  order_.push_back({Shape::Kind::Rect, rects_.size()});
  rects_.push_back({x, y, w, h, fill, opacity});
}

void Chart::line(std::vector<glm::dvec2> points, glm::dvec3 stroke, double stroke_width) {
  order_.push_back({Shape::Kind::Polyline, lines_.size()});
  lines_.push_back({std::move(points), stroke, stroke_width});
}

void Chart::text(double x, double y, std::string text, glm::dvec3 colour, double size, TextAnchor anchor) {
  order_.push_back({Shape::Kind::Text, texts_.size()});
  texts_.push_back({x, y, std::move(text), colour, size, anchor});
}

std::string Chart::svg() const {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << number(width_) << "\" height=\"" << number(height_)
    << "\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Shape& shape : order_) {
    if (shape.kind == Shape::Kind::Rect) {
      const Rect& r = rects_[shape.index];
      s << "<rect x=\"" << number(r.x) << "\" y=\"" << number(r.y) << "\" width=\"" << number(r.w) << "\" height=\""
        << number(r.h) << "\" fill=\"" << hex(r.fill) << "\"";
      if (r.opacity < 1.0) s << " fill-opacity=\"" << number(r.opacity) << "\"";
      s << "/>\n";
    } else if (shape.kind == Shape::Kind::Polyline) {
      const Polyline& l = lines_[shape.index];
      s << "<polyline fill=\"none\" stroke=\"" << hex(l.stroke) << "\" stroke-width=\"" << number(l.width)
        << "\" stroke-linejoin=\"round\" points=\"";
      for (std::size_t i = 0; i < l.points.size(); ++i)
        s << (i ? " " : "") << number(l.points[i].x) << "," << number(l.points[i].y);
      s << "\"/>\n";
    } else {
      const Text& t = texts_[shape.index];
      const char* anchor = t.anchor == TextAnchor::Start ? "start" : t.anchor == TextAnchor::Middle ? "middle" : "end";
      s << "<text x=\"" << number(t.x) << "\" y=\"" << number(t.y) << "\" font-size=\"" << number(t.size)
        << "\" fill=\"" << hex(t.colour) << "\" text-anchor=\"" << anchor << "\">" << svg_escaped(t.text) << "</text>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

Image Chart::raster(int scale) const {
  scale = std::max(1, scale);
  Canvas c{int(std::ceil(width_ * scale)), int(std::ceil(height_ * scale)), {}};
  c.pixels.assign(std::size_t(c.width) * std::size_t(c.height), glm::dvec3(1.0));
  for (const Shape& shape : order_) {
    if (shape.kind == Shape::Kind::Rect) {
      // Exact area coverage of each pixel, so thin bars and edges stay soft.
      const Rect& r = rects_[shape.index];
      const double x0 = r.x * scale, x1 = (r.x + r.w) * scale, y0 = r.y * scale, y1 = (r.y + r.h) * scale;
      for (int y = std::max(0, int(std::floor(y0))); y < std::min(c.height, int(std::ceil(y1))); ++y) {
        const double cy = std::min(y1, y + 1.0) - std::max(y0, double(y));
        for (int x = std::max(0, int(std::floor(x0))); x < std::min(c.width, int(std::ceil(x1))); ++x) {
          const double cx = std::min(x1, x + 1.0) - std::max(x0, double(x));
          c.blend(x, y, r.fill, cx * cy * r.opacity);
        }
      }
    } else if (shape.kind == Shape::Kind::Polyline) {
      // The coverage of the whole polyline first, so joints are not blended twice.
      const Polyline& l = lines_[shape.index];
      if (l.points.empty()) continue;
      const double half = 0.5 * l.width * scale;
      glm::dvec2 lo(1e300), hi(-1e300);
      for (const glm::dvec2& p : l.points) lo = glm::min(lo, p * double(scale)), hi = glm::max(hi, p * double(scale));
      const int xa = std::max(0, int(std::floor(lo.x - half - 1))), xb = std::min(c.width - 1, int(std::ceil(hi.x + half + 1)));
      const int ya = std::max(0, int(std::floor(lo.y - half - 1))), yb = std::min(c.height - 1, int(std::ceil(hi.y + half + 1)));
      if (xa > xb || ya > yb) continue;
      std::vector<double> coverage(std::size_t(xb - xa + 1) * std::size_t(yb - ya + 1), 0.0);
      const std::size_t stride = std::size_t(xb - xa + 1);
      for (std::size_t i = 0; i + 1 < std::max<std::size_t>(l.points.size(), 2); ++i) {
        const glm::dvec2 a = l.points[i] * double(scale), b = l.points[std::min(i + 1, l.points.size() - 1)] * double(scale);
        const int sx0 = std::max(xa, int(std::floor(std::min(a.x, b.x) - half - 1)));
        const int sx1 = std::min(xb, int(std::ceil(std::max(a.x, b.x) + half + 1)));
        const int sy0 = std::max(ya, int(std::floor(std::min(a.y, b.y) - half - 1)));
        const int sy1 = std::min(yb, int(std::ceil(std::max(a.y, b.y) + half + 1)));
        for (int y = sy0; y <= sy1; ++y)
          for (int x = sx0; x <= sx1; ++x) {
            const double d = segment_distance(glm::dvec2(x + 0.5, y + 0.5), a, b);
            double& cov = coverage[std::size_t(y - ya) * stride + std::size_t(x - xa)];
            cov = std::max(cov, std::clamp(half + 0.5 - d, 0.0, 1.0));
          }
      }
      for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) c.blend(x, y, l.stroke, coverage[std::size_t(y - ya) * stride + std::size_t(x - xa)]);
    } else {
      const Text& t = texts_[shape.index];
      // Glyph pixels of `dot` canvas pixels; caps about 0.7 of the font size, as in sans-serif.
      const int dot = std::max(1, int(std::lround(t.size * 0.7 * scale / 7.0)));
      const int advance = kGlyphAdvance * dot;
      const int text_width = int(t.text.size()) * advance - dot;
      int x = int(std::lround(t.x * scale));
      if (t.anchor == TextAnchor::Middle) x -= text_width / 2;
      if (t.anchor == TextAnchor::End) x -= text_width;
      const int top = int(std::lround(t.y * scale)) - 7 * dot;
      for (char ch : t.text) {
        const Glyph& g = glyph(ch);
        for (int row = 0; row < 7; ++row)
          for (int col = 0; col < 5; ++col)
            if (g.rows[std::size_t(row)][col] == '#')
              for (int dy = 0; dy < dot; ++dy)
                for (int dx = 0; dx < dot; ++dx) c.blend(x + col * dot + dx, top + row * dot + dy, t.colour, 1.0);
        x += advance;
      }
    }
  }
  Image image(c.width, c.height);
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x) {
      const glm::dvec3 p = c.pixels[std::size_t(y) * std::size_t(c.width) + std::size_t(x)];
      image.set_pixel(x, y, glm::vec4(float(srgb_decode(p.r)), float(srgb_decode(p.g)), float(srgb_decode(p.b)), 1.0f));
    }
  return image;
}

}  // namespace vkvol::cli
