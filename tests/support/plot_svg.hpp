#pragma once
// Reading back the SVG figures of modyn::plot in tests: groups by id, their
// texts, circles and rects, and the data rectangle ("plot-area") with the
// pixel mapping that an axis range implies there.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cstdio>
#include <string>
#include <vector>

namespace modyn::test {

// The SVG file parsed; fails the test (and returns the empty document's root,
// nullptr) when it is not well-formed XML with an <svg> root.
inline const tinyxml2::XMLElement* loadSvg(tinyxml2::XMLDocument& doc, const std::string& path) {
  const tinyxml2::XMLError err = doc.LoadFile(path.c_str());
  EXPECT_EQ(err, tinyxml2::XML_SUCCESS) << path << ": " << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  EXPECT_NE(root, nullptr) << path;
  if (root) {
    EXPECT_STREQ(root->Name(), "svg");
  }
  return root;
}

// The element with this id anywhere below `e` (nullptr if none).
inline const tinyxml2::XMLElement* svgById(const tinyxml2::XMLElement* e, const std::string& id) {
  if (!e) return nullptr;
  const char* own = e->Attribute("id");
  if (own && id == own) return e;
  for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
    if (auto* found = svgById(c, id)) return found;
  return nullptr;
}

// Every element named `name` below `e`, in document order.
inline void svgCollect(const tinyxml2::XMLElement* e, const char* name,
                       std::vector<const tinyxml2::XMLElement*>& out) {
  for (auto* c = e ? e->FirstChildElement() : nullptr; c; c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == name) out.push_back(c);
    svgCollect(c, name, out);
  }
}
inline std::vector<const tinyxml2::XMLElement*> svgAll(const tinyxml2::XMLElement* e,
                                                       const char* name) {
  std::vector<const tinyxml2::XMLElement*> out;
  svgCollect(e, name, out);
  return out;
}

// The contents of the <text> elements below `e`.
inline std::vector<std::string> svgTexts(const tinyxml2::XMLElement* e) {
  std::vector<std::string> out;
  for (auto* t : svgAll(e, "text")) out.emplace_back(t->GetText() ? t->GetText() : "");
  return out;
}

inline double svgNumber(const tinyxml2::XMLElement* e, const char* attribute) {
  double v = 0;
  EXPECT_EQ(e->QueryDoubleAttribute(attribute, &v), tinyxml2::XML_SUCCESS) << attribute;
  return v;
}

struct SvgColor {
  int r = 0, g = 0, b = 0;
};
// A "#rrggbb" fill.
inline SvgColor svgFill(const tinyxml2::XMLElement* e) {
  unsigned r = 0, g = 0, b = 0;
  const char* fill = e->Attribute("fill");
  EXPECT_TRUE(fill && std::sscanf(fill, "#%2x%2x%2x", &r, &g, &b) == 3)
      << (fill ? fill : "no fill");
  return {static_cast<int>(r), static_cast<int>(g), static_cast<int>(b)};
}

// The data rectangle and the mapping of data coordinates to its pixels for the
// axis ranges [x0, x1] and [y0, y1] (y up in the data, down in pixels).
struct SvgPlotArea {
  double x = 0, y = 0, w = 0, h = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  double px(double u) const { return x + (u - x0) / (x1 - x0) * w; }
  double py(double v) const { return y + h - (v - y0) / (y1 - y0) * h; }
  bool inside(double u, double v) const { return u >= x && u <= x + w && v >= y && v <= y + h; }
};
inline SvgPlotArea svgPlotArea(const tinyxml2::XMLElement* root, double x0, double x1, double y0,
                               double y1) {
  SvgPlotArea a{0, 0, 0, 0, x0, x1, y0, y1};
  const tinyxml2::XMLElement* r = svgById(root, "plot-area");
  EXPECT_NE(r, nullptr) << "no plot-area rect";
  if (!r) return a;
  EXPECT_STREQ(r->Name(), "rect");
  a.x = svgNumber(r, "x");
  a.y = svgNumber(r, "y");
  a.w = svgNumber(r, "width");
  a.h = svgNumber(r, "height");
  return a;
}

}  // namespace modyn::test
