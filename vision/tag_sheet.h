#pragma once
// Printable AprilTag sheets (`fgc tag-sheet`): the markers to glue on a robot
// (a list of ids and black-square sizes, shelf-packed on a page) or a camera
// calibration AprilGrid matching a board YAML of vision/calibration.h.
//
// Two outputs of one layout: SVG (vector, lengths in mm: print at "actual
// size" / 100 % and the tags have exactly their nominal size) and PNG (raster
// at a given dpi, with the PNG pHYs chunk set so that print dialogs also
// default to true size). A ruler of known length is printed on the page so
// the print scale can be checked with a calliper before measuring with it.
//
// Page frame: origin at the page's top-left corner, x right, y down, metres.
// Tags are drawn upright (bitmap row r at increasing page y), which is the
// board frame of an AprilGrid (x along a row, y along a column).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "fgc/util/status.h"
#include "fgc/vision/calibration.h"

namespace fgc::vision {

struct TagSheetOptions {
  double page_width_m = 0.210;  // A4 portrait
  double page_height_m = 0.297;
  double margin_m = 0.010;        // unprinted border of the page
  double gap_m = 0.006;           // white space between tags (outside their white border)
  bool labels = true;             // "id N  S mm" under each tag (markers only, not grids)
  double ruler_m = 0.050;         // scale check ruler at the page bottom (0 = none)
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct TagSheetItem {
  int id = 0;
  double size_m = 0;              // black-square edge
  Eigen::Vector2d page_centre_m;  // centre of the tag on the page
};

struct TagSheetLayout {
  std::string family = "tag36h11";
  double page_width_m = 0, page_height_m = 0;
  std::vector<TagSheetItem> items;
  bool labels = true;
  double ruler_m = 0;
  Eigen::Vector2d ruler_origin_m = Eigen::Vector2d::Zero();  // left end of the ruler
  bool is_grid = false;
  CalibrationBoard board;  // when is_grid
  std::string title;       // printed at the top
  Eigen::Vector2d title_origin_m = Eigen::Vector2d::Zero();
};

struct TagRequest {
  int id = 0;
  double size_m = 0;  // black-square edge
};

// Shelf-packs the tags in the given order; an error names the first tag that
// does not fit the page (with the page and margin sizes) or a bad id/size.
util::Expected<TagSheetLayout> LayoutTagSheet(const std::string& family,
                                              const std::vector<TagRequest>& tags,
                                              const TagSheetOptions& options = {});
// Centres the AprilGrid on the page; error if it does not fit.
util::Expected<TagSheetLayout> LayoutAprilGrid(const CalibrationBoard& board,
                                               const TagSheetOptions& options = {});

// Vector drawing, lengths in mm (width="210mm" ...), one <rect> per black cell run.
std::string TagSheetSvg(const TagSheetLayout& layout);
// Grey 8-bit raster at dpi; cell edges are rounded to pixels (error <= 0.5 px).
cv::Mat RenderTagSheet(const TagSheetLayout& layout, double dpi);
// PNG with the pHYs chunk (pixels per metre from dpi); atomic write.
util::Status WritePngWithDpi(const std::string& path, const cv::Mat& image, double dpi);
// Board YAML (Kalibr keys, as LoadBoard reads) of a grid layout.
std::string BoardYaml(const CalibrationBoard& board);

}  // namespace fgc::vision
