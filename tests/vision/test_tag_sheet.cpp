// Printable tag sheets (vision/tag_sheet.h): the printed tags must be
// detected with their nominal size and, for an AprilGrid, with the board
// geometry calibrate-camera assumes for the board YAML written beside it.
#include "fgc/vision/tag_sheet.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <opencv2/imgcodecs.hpp>

#include "fgc/vision/apriltag_detector.h"
#include "fgc/vision/calibration.h"

namespace fgc::vision {
namespace {

std::string Scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("fgc_tag_sheet_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::map<int, TagDetection> Detect(const cv::Mat& grey) {
  AprilTagDetectorOptions o;
  o.quad_decimate = 4;  // big tags; corners are still refined at full resolution
  AprilTagDetector det(o);
  std::map<int, TagDetection> m;
  for (const TagDetection& d : det.Detect(grey)) m[d.id] = d;
  return m;
}

// Page metres -> OpenCV pixel coordinates (pixel i covers [i, i+1) of the page raster).
cv::Point2d PagePx(const Eigen::Vector2d& p_m, double dpi) {
  const double ppm = dpi / 0.0254;
  return {p_m.x() * ppm - 0.5, p_m.y() * ppm - 0.5};
}

TEST(TagSheet, MarkersDetectedAtNominalSizeAndPlace) {
  const double dpi = 300;
  auto l = LayoutTagSheet("tag36h11", {{0, 0.020}, {1, 0.020}, {10, 0.012}, {5, 0.030}});
  ASSERT_TRUE(l.ok()) << l.status().message();
  const cv::Mat img = RenderTagSheet(*l, dpi);
  // A4 at 300 dpi: 210 mm / 25.4 * 300 = 2480.3 -> 2480 px wide, 3507.9 -> 3508 high.
  EXPECT_EQ(img.cols, 2480);
  EXPECT_EQ(img.rows, 3508);
  const auto found = Detect(img);
  ASSERT_EQ(l->items.size(), 4u);
  for (const TagSheetItem& t : l->items) {
    ASSERT_TRUE(found.count(t.id)) << "tag " << t.id << " not detected on the printed sheet";
    const TagDetection& d = found.at(t.id);
    const cv::Point2d c = PagePx(t.page_centre_m, dpi);
    EXPECT_NEAR(d.centre_px.x, c.x, 0.5) << t.id;
    EXPECT_NEAR(d.centre_px.y, c.y, 0.5) << t.id;
    double edge = 0;
    for (int k = 0; k < 4; ++k) edge += cv::norm(d.corners_px[k] - d.corners_px[(k + 1) % 4]) / 4;
    EXPECT_NEAR(edge, t.size_m / 0.0254 * dpi, 1.0) << t.id;
  }
  // Tags do not overlap (centre distance >= sum of half outer widths, 10/8 of the size).
  for (size_t i = 0; i < l->items.size(); ++i)
    for (size_t j = i + 1; j < l->items.size(); ++j) {
      const auto& a = l->items[i];
      const auto& b = l->items[j];
      const Eigen::Vector2d d = (a.page_centre_m - b.page_centre_m).cwiseAbs();
      const double half = 0.5 * 10.0 / 8.0 * (a.size_m + b.size_m);
      EXPECT_TRUE(d.x() >= half || d.y() >= half) << a.id << " overlaps " << b.id;
    }
}

TEST(TagSheet, AprilGridMatchesTheBoardCalibrateCameraUses) {
  const double dpi = 200;
  CalibrationBoard b;
  b.tag_cols = 5;
  b.tag_rows = 4;
  b.tag_size_m = 0.025;
  b.tag_spacing = 0.3;
  b.start_id = 3;
  auto l = LayoutAprilGrid(b);
  ASSERT_TRUE(l.ok()) << l.status().message();
  ASSERT_EQ(l->items.size(), 20u);
  // The board YAML written for the print reads back as the same board.
  const std::string yaml = Scratch("board.yaml");
  std::ofstream(yaml) << BoardYaml(l->board);
  auto back = LoadBoard(yaml);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->tag_cols, 5);
  EXPECT_EQ(back->tag_rows, 4);
  EXPECT_EQ(back->start_id, 3);
  EXPECT_DOUBLE_EQ(back->tag_size_m, 0.025);
  EXPECT_DOUBLE_EQ(back->tag_spacing, 0.3);

  const cv::Mat img = RenderTagSheet(*l, dpi);
  const auto found = Detect(img);
  // Board frame -> page: the first tag's centre is the board origin, axes parallel.
  const Eigen::Vector2d origin = l->items.front().page_centre_m;
  int checked = 0;
  for (int id = 3; id < 23; ++id) {
    ASSERT_TRUE(found.count(id)) << "grid tag " << id << " not detected";
    std::array<Eigen::Vector3d, 4> corners;
    ASSERT_TRUE(back->TagCorners(id, &corners));
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d want = PagePx(origin + corners[k].head<2>(), dpi);
      EXPECT_NEAR(found.at(id).corners_px[k].x, want.x, 0.6) << "tag " << id << " corner " << k;
      EXPECT_NEAR(found.at(id).corners_px[k].y, want.y, 0.6) << "tag " << id << " corner " << k;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 80);
}

TEST(TagSheet, PngCarriesItsDpiWithAValidChunk) {
  auto l = LayoutTagSheet("tag36h11", {{7, 0.015}});
  ASSERT_TRUE(l.ok());
  const std::string path = Scratch("sheet.png");
  ASSERT_TRUE(WritePngWithDpi(path, RenderTagSheet(*l, 150), 150).ok());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Signature (8) + IHDR (25), then pHYs: length 9, type, x, y, unit, CRC.
  ASSERT_GT(bytes.size(), 54u);
  EXPECT_EQ(bytes.substr(37, 4), "pHYs");
  auto u32 = [&](size_t at) {
    return (uint32_t(uint8_t(bytes[at])) << 24) | (uint32_t(uint8_t(bytes[at + 1])) << 16) |
           (uint32_t(uint8_t(bytes[at + 2])) << 8) | uint32_t(uint8_t(bytes[at + 3]));
  };
  EXPECT_EQ(u32(33), 9u);
  EXPECT_EQ(u32(41), 5906u);  // 150 dpi = 150 / 0.0254 = 5905.5 px/m, rounded
  EXPECT_EQ(u32(45), 5906u);
  EXPECT_EQ(bytes[49], 1);  // metre
  // CRC over type + data, computed with zlib (independent of the writer's own CRC).
  const uint32_t crc =
      static_cast<uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data() + 37), 13));
  EXPECT_EQ(u32(50), crc);
  const cv::Mat back = cv::imread(path, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.cols, 1240);  // 210 mm at 150 dpi = 1240.2 px
}

TEST(TagSheet, SvgIsInMillimetres) {
  auto l = LayoutTagSheet("tag36h11", {{0, 0.020}});
  ASSERT_TRUE(l.ok());
  const std::string svg = TagSheetSvg(*l);
  EXPECT_NE(svg.find("width=\"210mm\" height=\"297mm\" viewBox=\"0 0 210 297\""),
            std::string::npos);
  EXPECT_NE(svg.find("<g id=\"tag0\""), std::string::npos);
  EXPECT_NE(svg.find("id 0  20 mm"), std::string::npos);
  // A black cell of a 20 mm tag36h11 is 20/8 = 2.5 mm high.
  EXPECT_NE(svg.find("height=\"2.5\""), std::string::npos);
}

TEST(TagSheet, ErrorsNameWhatDoesNotFit) {
  auto big = LayoutTagSheet("tag36h11", {{0, 0.020}, {1, 0.200}});
  ASSERT_FALSE(big.ok());
  EXPECT_NE(big.status().message().find("tag 1 (200 mm"), std::string::npos)
      << big.status().message();
  auto id = LayoutTagSheet("tag16h5", {{40, 0.020}});
  ASSERT_FALSE(id.ok());
  EXPECT_NE(id.status().message().find("tag id 40 is not in tag16h5 (ids 0..29)"),
            std::string::npos)
      << id.status().message();
  CalibrationBoard b;
  b.tag_cols = b.tag_rows = 9;
  b.tag_size_m = 0.03;
  auto grid = LayoutAprilGrid(b);
  ASSERT_FALSE(grid.ok());
  // 8 pitches of 39 mm + one tag with its border (37.5 mm) = 349.5 mm.
  EXPECT_NE(grid.status().message().find("grid is 349.5 x 349.5 mm"), std::string::npos)
      << grid.status().message();
}

}  // namespace
}  // namespace fgc::vision
