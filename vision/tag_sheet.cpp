#include "fgc/vision/tag_sheet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "fgc/util/atomic_file.h"
#include "fgc/util/options_check.h"
#include "fgc/vision/apriltag_detector.h"
#include "fgc/vision/media_io.h"

namespace fgc::vision {
namespace {

constexpr double kLabelHeight_m = 0.0025;  // text height of labels
constexpr double kLabelBand_m = 0.0045;    // space reserved under a tag for its label
constexpr double kTitleBand_m = 0.007;
constexpr double kRulerBand_m = 0.010;
constexpr double kLine_m = 0.0003;  // ruler line width

struct TagGeometry {
  int black_cells = 8;
  int total_cells = 10;
  double cell_m = 0;
  double outer_m = 0;  // with the white border
};

TagGeometry Geometry(const std::string& family, double size_m) {
  TagGeometry g;
  cv::Mat bm = AprilTagBitmap(family, 0, &g.black_cells);
  g.total_cells = bm.cols;
  g.cell_m = size_m / g.black_cells;
  g.outer_m = g.total_cells * g.cell_m;
  return g;
}

std::string Mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", m * 1e3);
  std::string s(buf);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// A tag's bitmap (white border included) and where its top-left cell lies on the page.
struct PlacedBitmap {
  cv::Mat bitmap;
  double cell_m = 0, x0_m = 0, y0_m = 0;
};
PlacedBitmap Place(const std::string& family, const TagSheetItem& t) {
  PlacedBitmap p;
  int black_cells = 0;
  p.bitmap = AprilTagBitmap(family, t.id, &black_cells);
  p.cell_m = t.size_m / black_cells;
  p.x0_m = t.page_centre_m.x() - 0.5 * p.bitmap.cols * p.cell_m;
  p.y0_m = t.page_centre_m.y() - 0.5 * p.bitmap.rows * p.cell_m;
  return p;
}

// Text for an SVG element: & < > " ' as entities; control bytes (not allowed in XML 1.0) '?'.
// The title holds the family name; a layout built in code can hold anything.
std::string XmlText(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c < 0x20 || c == 0x7f ? '?' : static_cast<char>(c);
    }
  }
  return out;
}

std::string Label(const TagSheetItem& t) {
  return "id " + std::to_string(t.id) + "  " + Mm(t.size_m) + " mm";
}

void PlaceRuler(const TagSheetOptions& o, TagSheetLayout* l) {
  l->title_origin_m = {o.margin_m, o.margin_m + 0.004};
  l->ruler_m = o.ruler_m;
  l->ruler_origin_m = {o.margin_m, o.page_height_m - o.margin_m - 0.5 * kRulerBand_m};
}

}  // namespace

util::Status TagSheetOptions::Validate() const {
  return util::OptionsCheck()
      .Positive("page_width_m", page_width_m, "m")
      .Positive("page_height_m", page_height_m, "m")
      .NonNegative("margin_m", margin_m, "m")
      .NonNegative("gap_m", gap_m, "m")
      .NonNegative("ruler_m", ruler_m, "m")
      .That(ruler_m <= page_width_m - 2 * margin_m, "ruler_m",
            "a ruler that fits the " + Mm(page_width_m) + " mm page width inside the margins",
            Mm(ruler_m) + " mm");
}

util::Expected<TagSheetLayout> LayoutTagSheet(const std::string& family,
                                              const std::vector<TagRequest>& tags,
                                              const TagSheetOptions& o) {
  if (!IsSupportedTagFamily(family))
    return util::InvalidArgument("unknown tag family '" + family + "'");
  FGC_RETURN_IF_ERROR(o.Validate());
  if (tags.empty()) return util::InvalidArgument("tag sheet: no tags requested");
  const int ncodes = TagFamilySize(family);
  TagSheetLayout l;
  l.family = family;
  l.page_width_m = o.page_width_m;
  l.page_height_m = o.page_height_m;
  l.labels = o.labels;
  PlaceRuler(o, &l);
  const double label = o.labels ? kLabelBand_m : 0.0;
  const double x_max = o.page_width_m - o.margin_m;
  const double y_max = o.page_height_m - o.margin_m - (o.ruler_m > 0 ? kRulerBand_m : 0.0);
  double x = o.margin_m, y = o.margin_m + kTitleBand_m, row_h = 0;
  for (const TagRequest& t : tags) {
    if (t.id < 0 || t.id >= ncodes)
      return util::InvalidArgument("tag sheet: tag id " + std::to_string(t.id) + " is not in " +
                                   family + " (ids 0.." + std::to_string(ncodes - 1) + ")");
    if (!(t.size_m > 0) || !std::isfinite(t.size_m))
      return util::InvalidArgument("tag sheet: tag " + std::to_string(t.id) +
                                   ": size must be a positive length");
    const double w = Geometry(family, t.size_m).outer_m, h = w + label;
    if (x + w > x_max && x > o.margin_m) {  // next shelf
      x = o.margin_m;
      y += row_h + o.gap_m;
      row_h = 0;
    }
    if (x + w > x_max || y + h > y_max)
      return util::InvalidArgument(
          "tag sheet: tag " + std::to_string(t.id) + " (" + Mm(t.size_m) + " mm, " + Mm(w) +
          " mm with its white border) does not fit on the " + Mm(o.page_width_m) + " x " +
          Mm(o.page_height_m) + " mm page with " + Mm(o.margin_m) +
          " mm margins after the tags before it; use fewer or smaller tags or a larger page");
    l.items.push_back({t.id, t.size_m, {x + 0.5 * w, y + 0.5 * w}});
    x += w + o.gap_m;
    row_h = std::max(row_h, h);
  }
  l.title = family + " markers - print at 100 % (actual size), check the ruler";
  return l;
}

util::Expected<TagSheetLayout> LayoutAprilGrid(const CalibrationBoard& board,
                                               const TagSheetOptions& o) {
  if (board.type != CalibrationBoard::Type::kAprilGrid)
    return util::InvalidArgument(
        "tag sheet: only aprilgrid boards are printed (print a "
        "chessboard with any chessboard generator)");
  FGC_RETURN_IF_ERROR(board.Validate("tag sheet board"));
  FGC_RETURN_IF_ERROR(o.Validate());
  const int ncodes = TagFamilySize(board.family);
  const int last = board.start_id + board.tag_rows * board.tag_cols - 1;
  if (board.start_id < 0 || last >= ncodes)
    return util::InvalidArgument("tag sheet: grid ids " + std::to_string(board.start_id) + ".." +
                                 std::to_string(last) + " are not all in " + board.family +
                                 " (ids 0.." + std::to_string(ncodes - 1) + ")");
  const TagGeometry g = Geometry(board.family, board.tag_size_m);
  const double pitch = (1.0 + board.tag_spacing) * board.tag_size_m;
  const double w = (board.tag_cols - 1) * pitch + g.outer_m;
  const double h = (board.tag_rows - 1) * pitch + g.outer_m;
  const double avail_w = o.page_width_m - 2 * o.margin_m;
  const double avail_h =
      o.page_height_m - 2 * o.margin_m - kTitleBand_m - (o.ruler_m > 0 ? kRulerBand_m : 0.0);
  if (w > avail_w || h > avail_h)
    return util::InvalidArgument("tag sheet: the " + std::to_string(board.tag_cols) + " x " +
                                 std::to_string(board.tag_rows) + " grid is " + Mm(w) + " x " +
                                 Mm(h) + " mm but the page leaves " + Mm(avail_w) + " x " +
                                 Mm(avail_h) + " mm; use smaller tags or a larger page");
  TagSheetLayout l;
  l.family = board.family;
  l.page_width_m = o.page_width_m;
  l.page_height_m = o.page_height_m;
  l.labels = false;
  l.is_grid = true;
  l.board = board;
  PlaceRuler(o, &l);
  const Eigen::Vector2d first(o.margin_m + 0.5 * (avail_w - w) + 0.5 * g.outer_m,
                              o.margin_m + kTitleBand_m + 0.5 * (avail_h - h) + 0.5 * g.outer_m);
  for (int r = 0; r < board.tag_rows; ++r)
    for (int c = 0; c < board.tag_cols; ++c)
      l.items.push_back({board.start_id + r * board.tag_cols + c, board.tag_size_m,
                         first + pitch * Eigen::Vector2d(c, r)});
  l.title = board.family + " aprilgrid " + std::to_string(board.tag_cols) + "x" +
            std::to_string(board.tag_rows) + ", tag " + Mm(board.tag_size_m) + " mm, spacing " +
            Mm(board.tag_spacing * 1e-3) + " - print at 100 %, check the ruler, glue flat";
  return l;
}

std::string TagSheetSvg(const TagSheetLayout& l) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Mm(l.page_width_m)
    << "mm\" height=\"" << Mm(l.page_height_m) << "mm\" viewBox=\"0 0 " << Mm(l.page_width_m) << " "
    << Mm(l.page_height_m) << "\">\n"
    << "<!-- fgc tag-sheet: lengths in mm; print at actual size (100 %) -->\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << Mm(l.title_origin_m.x()) << "\" y=\"" << Mm(l.title_origin_m.y())
    << "\" font-family=\"sans-serif\" font-size=\"3\">" << XmlText(l.title) << "</text>\n";
  for (const TagSheetItem& t : l.items) {
    const PlacedBitmap pb = Place(l.family, t);
    const cv::Mat& bm = pb.bitmap;
    const double cell = pb.cell_m, x0 = pb.x0_m, y0 = pb.y0_m;
    s << "<g id=\"tag" << t.id << "\" fill=\"black\" shape-rendering=\"crispEdges\">\n";
    for (int r = 0; r < bm.rows; ++r) {
      for (int c = 0; c < bm.cols;) {
        if (bm.at<uint8_t>(r, c) != 0) {
          ++c;
          continue;
        }
        int run = 1;
        while (c + run < bm.cols && bm.at<uint8_t>(r, c + run) == 0) ++run;
        s << "<rect x=\"" << Mm(x0 + c * cell) << "\" y=\"" << Mm(y0 + r * cell) << "\" width=\""
          << Mm(run * cell) << "\" height=\"" << Mm(cell) << "\"/>\n";
        c += run;
      }
    }
    s << "</g>\n";
    if (l.labels)
      s << "<text x=\"" << Mm(t.page_centre_m.x()) << "\" y=\""
        << Mm(y0 + bm.rows * cell + kLabelHeight_m + 0.0008)
        << "\" text-anchor=\"middle\" font-family=\"sans-serif\" font-size=\"" << Mm(kLabelHeight_m)
        << "\">" << XmlText(Label(t)) << "</text>\n";
  }
  if (l.ruler_m > 0) {
    const Eigen::Vector2d o = l.ruler_origin_m;
    s << "<g stroke=\"black\" stroke-width=\"" << Mm(kLine_m) << "\">\n"
      << "<line x1=\"" << Mm(o.x()) << "\" y1=\"" << Mm(o.y()) << "\" x2=\""
      << Mm(o.x() + l.ruler_m) << "\" y2=\"" << Mm(o.y()) << "\"/>\n";
    for (int k = 0; k * 0.01 <= l.ruler_m + 1e-12; ++k)
      s << "<line x1=\"" << Mm(o.x() + k * 0.01) << "\" y1=\"" << Mm(o.y() - 0.002) << "\" x2=\""
        << Mm(o.x() + k * 0.01) << "\" y2=\"" << Mm(o.y()) << "\"/>\n";
    s << "</g>\n<text x=\"" << Mm(o.x() + l.ruler_m + 0.003) << "\" y=\"" << Mm(o.y() + 0.001)
      << "\" font-family=\"sans-serif\" font-size=\"3\">" << Mm(l.ruler_m)
      << " mm: measure it to check the print scale</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

cv::Mat RenderTagSheet(const TagSheetLayout& l, double dpi) {
  FGC_CHECK(dpi > 0, "RenderTagSheet: dpi must be positive");
  const double ppm = dpi / 0.0254;
  auto px = [ppm](double m) { return static_cast<int>(std::lround(m * ppm)); };
  cv::Mat img(px(l.page_height_m), px(l.page_width_m), CV_8UC1, cv::Scalar(255));
  int base = 0;
  const cv::Size ref = cv::getTextSize("0", cv::FONT_HERSHEY_SIMPLEX, 1.0, 1, &base);
  auto text = [&](const std::string& str, double x_m, double y_m, double height_m, bool centred) {
    const double scale = height_m * ppm / ref.height;
    const int thick = std::max(1, static_cast<int>(std::lround(scale * 1.5)));
    const cv::Size sz = cv::getTextSize(str, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
    const int x = centred ? px(x_m) - sz.width / 2 : px(x_m);
    cv::putText(img, str, {x, px(y_m)}, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0), thick,
                cv::LINE_AA);
  };
  text(l.title, l.title_origin_m.x(), l.title_origin_m.y(), 0.0022, false);
  for (const TagSheetItem& t : l.items) {
    const PlacedBitmap pb = Place(l.family, t);
    const cv::Mat& bm = pb.bitmap;
    const double cell = pb.cell_m, x0 = pb.x0_m, y0 = pb.y0_m;
    for (int r = 0; r < bm.rows; ++r)
      for (int c = 0; c < bm.cols; ++c) {
        if (bm.at<uint8_t>(r, c) != 0) continue;
        // Rounded cell edges: neighbouring cells share edges, no gaps.
        const cv::Rect rect(cv::Point(px(x0 + c * cell), px(y0 + r * cell)),
                            cv::Point(px(x0 + (c + 1) * cell), px(y0 + (r + 1) * cell)));
        img(rect & cv::Rect(0, 0, img.cols, img.rows)).setTo(0);
      }
    if (l.labels)
      text(Label(t), t.page_centre_m.x(), y0 + bm.rows * cell + kLabelHeight_m + 0.0008,
           0.8 * kLabelHeight_m, true);
  }
  if (l.ruler_m > 0) {
    const Eigen::Vector2d o = l.ruler_origin_m;
    const int thick = std::max(1, px(kLine_m));
    cv::line(img, {px(o.x()), px(o.y())}, {px(o.x() + l.ruler_m), px(o.y())}, cv::Scalar(0), thick);
    for (int k = 0; k * 0.01 <= l.ruler_m + 1e-12; ++k)
      cv::line(img, {px(o.x() + k * 0.01), px(o.y() - 0.002)}, {px(o.x() + k * 0.01), px(o.y())},
               cv::Scalar(0), thick);
    text(Mm(l.ruler_m) + " mm: measure it to check the print scale", o.x() + l.ruler_m + 0.003,
         o.y() + 0.001, 0.0022, false);
  }
  return img;
}

namespace {
uint32_t Crc32(const uint8_t* data, size_t n, uint32_t crc = 0xffffffffu) {
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc;
}
void PutU32(std::vector<uint8_t>* v, uint32_t x) {
  for (int s = 24; s >= 0; s -= 8) v->push_back(static_cast<uint8_t>(x >> s));
}
}  // namespace

util::Status WritePngWithDpi(const std::string& path, const cv::Mat& image, double dpi) {
  FGC_ASSIGN_OR_RETURN(const MediaIo* media, Media());
  std::vector<uint8_t> png;
  if (!media->EncodePng(image, &png) || png.size() < 33)
    return util::IoError(path + ": PNG encoding failed");
  // pHYs goes right after IHDR (8-byte signature + 25-byte IHDR chunk).
  const uint32_t ppm = static_cast<uint32_t>(std::lround(dpi / 0.0254));
  std::vector<uint8_t> chunk;
  PutU32(&chunk, 9);
  for (char ch : std::string("pHYs")) chunk.push_back(static_cast<uint8_t>(ch));
  PutU32(&chunk, ppm);
  PutU32(&chunk, ppm);
  chunk.push_back(1);  // unit: metre
  PutU32(&chunk, Crc32(chunk.data() + 4, chunk.size() - 4) ^ 0xffffffffu);
  png.insert(png.begin() + 33, chunk.begin(), chunk.end());
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, std::string(png.begin(), png.end())));
  return {};
}

std::string BoardYaml(const CalibrationBoard& b) {
  std::ostringstream s;
  s.precision(10);
  s << "# AprilGrid printed by fgc tag-sheet (vision/calibration.h board format; lengths in m)\n"
    << "target_type: aprilgrid\n"
    << "tagCols: " << b.tag_cols << "\n"
    << "tagRows: " << b.tag_rows << "\n"
    << "tagSize: " << b.tag_size_m << "\n"
    << "tagSpacing: " << b.tag_spacing << "\n"
    << "startId: " << b.start_id << "\n"
    << "family: " << b.family << "\n";
  return s.str();
}

}  // namespace fgc::vision
