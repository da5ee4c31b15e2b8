// A small chart canvas: rectangles, polylines and text, drawn once and then written either as SVG
// or rasterised into an image (for PNG), so both files show the same figure. Coordinates are SVG
// user units with y down; colours are display (sRGB-encoded) values in [0,1].
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <vector>

#include "vkvol/image.h"

namespace vkvol::cli {

enum class TextAnchor { Start, Middle, End };

// Text made safe inside SVG markup (<, >, &, ").
std::string svg_escaped(const std::string& text);

class Chart {
 public:
  Chart(double width, double height) : width_(width), height_(height) {}

  void rect(double x, double y, double w, double h, glm::dvec3 fill, double opacity = 1.0);
  void line(std::vector<glm::dvec2> points, glm::dvec3 stroke, double stroke_width = 1.0);
  // `y` is the baseline.
  void text(double x, double y, std::string text, glm::dvec3 colour = glm::dvec3(0.0), double size = 12.0,
            TextAnchor anchor = TextAnchor::Start);

  std::string svg() const;
  // `scale` pixels per user unit. Text is drawn with a built-in 5x7 capital font (lower case
  // shows as capitals, characters it lacks as '?'), so the PNG needs no font library.
  Image raster(int scale = 2) const;

 private:
  struct Rect {
    double x, y, w, h;
    glm::dvec3 fill;
    double opacity;
  };
  struct Polyline {
    std::vector<glm::dvec2> points;
    glm::dvec3 stroke;
    double width;
  };
  struct Text {
    double x, y;
    std::string text;
    glm::dvec3 colour;
    double size;
    TextAnchor anchor;
  };
  // Drawing order matters; each shape is one of the three.
  struct Shape {
    enum class Kind { Rect, Polyline, Text } kind;
    std::size_t index;
  };

  double width_, height_;
  std::vector<Rect> rects_;
  std::vector<Polyline> lines_;
  std::vector<Text> texts_;
  std::vector<Shape> order_;
};

}  // namespace vkvol::cli
