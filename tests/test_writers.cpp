// Writers: .npy and PNG round trips, JSON, and the all-or-nothing output folder.
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "io/atomic_output.hpp"
#include "io/json_reader.hpp"
#include "io/json_writer.hpp"
#include "io/npy.hpp"
#include "io/png_writer.hpp"
#include "render/plot.hpp"
#include "render/projections.hpp"
#include "test_support.hpp"

namespace nlos {
namespace {
namespace fs = std::filesystem;

TEST(NpyWriter, Float32RoundTripKeepsShapeAndValues) {
  const std::string path = test::scratch_dir("npyw") + "/v.npy";
  std::vector<float> v(5 * 4 * 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.25f * i - 3.0f;
  write_npy_f32(path, {5, 4, 3}, v.data());
  const NpyArray a = read_npy(path);
  EXPECT_EQ(a.dtype, "<f4");
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{5, 4, 3}));
  ASSERT_EQ(a.values.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(a.values[i], v[i]);
  // header + data padded to a 64-byte boundary, as numpy writes it
  EXPECT_EQ((fs::file_size(path) - v.size() * 4) % 64, 0u);
}

TEST(NpyWriter, Float64AndOneDimensional) {
  const std::string path = test::scratch_dir("npyw") + "/d.npy";
  const std::vector<double> v = {1.5, -2.25, 1e-300};
  write_npy_f64(path, {3}, v.data());
  const NpyArray a = read_npy(path);
  EXPECT_EQ(a.shape, (std::vector<std::size_t>{3}));
  EXPECT_EQ(a.values, v);
}

TEST(PngWriter, RoundTripKeepsPixels) {
  const std::string path = test::scratch_dir("png") + "/i.png";
  RgbImage img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) {
      img.pixel(x, y)[0] = static_cast<std::uint8_t>(x * 30);
      img.pixel(x, y)[1] = static_cast<std::uint8_t>(y * 50);
      img.pixel(x, y)[2] = 7;
    }
  write_png(path, img);
  const RgbImage back = read_png(path);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST(Projections, FrontViewFlipsXAndKeepsMaximum) {
  Volume v(3, 2, 4);
  v.voxel_z_m = 0.01;
  v.voxel_x_m = v.voxel_y_m = 0.02;
  v.at(1, 0, 0) = 5;  // x = 0 appears at the right edge
  v.at(2, 1, 3) = 2;
  const Image2d front = project_front(v);
  EXPECT_EQ(front.width, 4);
  EXPECT_EQ(front.height, 2);
  EXPECT_EQ(front.at(3, 0), 5);
  EXPECT_EQ(front.at(0, 1), 2);
  const Image2d depth = depth_of_maximum(v, 0.5);
  EXPECT_NEAR(depth.at(3, 0), 0.01, 1e-9);
  EXPECT_TRUE(std::isnan(depth.at(0, 1)));  // 2 < 0.5 * 5: masked
  const Image2d top = to_physical_aspect(project_top(v), DepthAxis::Rows, 0.01, 0.02);
  EXPECT_EQ(top.height, 2);  // 3 slices of 1 cm shown at 2 cm a pixel
}

TEST(Projections, OverASliceRangeKeepTheirSlicesAndPeaks) {
  Volume v(5, 2, 3);
  v.voxel_z_m = 0.01;
  v.voxel_x_m = v.voxel_y_m = 0.01;
  v.at(0, 0, 0) = 9;  // outside the range: must not show
  v.at(2, 0, 0) = 4;
  v.at(3, 0, 0) = 4;  // a tie: the first slice wins
  v.at(3, 1, 2) = 1;
  v.at(4, 1, 1) = 3;
  const VolumeProjections p = project_volume(v, {2, 4});
  EXPECT_EQ(p.top.height, 3);
  EXPECT_EQ(p.side.width, 3);
  EXPECT_EQ(p.front.at(2, 0), 4);        // x = 0 at the right edge
  EXPECT_EQ(p.peak_slice[0 * 3 + 2], 2);
  EXPECT_EQ(p.front.at(0, 1), 1);
  EXPECT_EQ(p.peak_slice[1 * 3 + 0], 3);
  EXPECT_EQ(p.top.at(1, 2), 3);          // slice 4 is row 2 of the top view
  EXPECT_EQ(p.side.at(1, 0), 4);         // slice 3, y = 0
  EXPECT_EQ(p.side.at(0, 1), 0);
  const Image2d depth = depth_of_maximum(p, v, 0.3);  // masks below 0.3 x 4
  EXPECT_NEAR(depth.at(2, 0), 0.02, 1e-9);
  EXPECT_NEAR(depth.at(1, 1), 0.04, 1e-9);
  EXPECT_TRUE(std::isnan(depth.at(0, 1)));
}

// plot_panels draws each series to its own peak, or on the scale of the series scale_of names
// (a fit laid over its counts): half the counts' peak then reaches half the plot's height.
TEST(PlotPanels, ASeriesOnAnotherSeriesScaleReachesItsShareOfTheHeight) {
  const Colour red{220, 0, 0}, blue{0, 0, 220};
  auto top_row_of = [](const RgbImage& img, const Colour& c) {
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const std::uint8_t* p = const_cast<RgbImage&>(img).pixel(x, y);
        if (p[0] == c[0] && p[1] == c[1] && p[2] == c[2] && y > 20) return y;  // below the title and legend
      }
    return -1;
  };
  PlotPanel panel;
  panel.series = {{{0, 0, 0, 10, 0, 0, 0}, red, "A"}, {{0, 5, 0, 0, 0, 0, 0}, blue, "B", 0}};
  const RgbImage shared = plot_panels({panel}, 640, 180);
  panel.series[1].scale_of = -1;
  const RgbImage own = plot_panels({panel}, 640, 180);
  // The plot spans rows 22 (top) to 160 (bottom) of a 180-row panel.
  EXPECT_NEAR(top_row_of(own, red), 22, 1);
  EXPECT_NEAR(top_row_of(own, blue), 22, 1) << "its own peak at the top";
  EXPECT_NEAR(top_row_of(shared, blue), 91, 1) << "half of A's peak: half way up";
}

TEST(JsonWriter, EscapesAndOrders) {
  Json j = Json::object();
  j["b"] = 1;
  j["a"] = "x\"y\n";
  j["c"] = Json(Json::Array{1.5, true, nullptr});
  const std::string s = j.dump(0);
  EXPECT_LT(s.find("\"b\""), s.find("\"a\""));
  EXPECT_NE(s.find("\"x\\\"y\\n\""), std::string::npos);
  EXPECT_NE(s.find("1.5"), std::string::npos);
  EXPECT_NE(s.find("null"), std::string::npos);
}

// What the writer writes, the reader reads back to the same text: order, escapes, numbers
// of every size the reports hold, and the kinds the accessors tell apart.
TEST(JsonReader, ReadsBackWhatTheWriterWrote) {
  Json j = Json::object();
  j["name"] = "a \"quoted\"\tname\nwith\x01 control";
  j["count"] = 4095;
  j["tiny"] = 1.25e-300;
  j["negative"] = -0.0431;
  j["flags"] = Json(Json::Array{true, false, nullptr});
  Json inner = Json::object();
  inner["ssim"] = 0.2345678901;
  inner["empty"] = Json::array();
  j["inner"] = inner;
  const std::string text = j.dump();
  const Json back = parse_json(text, "test");
  EXPECT_EQ(back.dump(), text);
  ASSERT_NE(back.find("name"), nullptr);
  EXPECT_EQ(*back.find("name")->text(), "a \"quoted\"\tname\nwith\x01 control");
  EXPECT_EQ(*back.find("count")->number(), 4095);
  EXPECT_DOUBLE_EQ(*back.find("tiny")->number(), 1.25e-300);
  EXPECT_EQ(back.find("count")->text(), nullptr) << "a number is not a string";
  EXPECT_EQ(back.find("missing"), nullptr);
  ASSERT_NE(back.find("flags")->items(), nullptr);
  EXPECT_TRUE(*(*back.find("flags")->items())[0].boolean());
  EXPECT_NEAR(*back.find("inner")->find("ssim")->number(), 0.2345678901, 1e-12);
  // Escapes the writer never emits but other JSON may hold.
  const Json other = parse_json(R"({"u": "\u00e9\u20ac\ud83d\ude00\/"})", "test");
  EXPECT_EQ(*other.find("u")->text(), "\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80/");
}

// Text that is not JSON is an InputError naming the source and the line, never a crash:
// truncated files, stray commas, bad numbers and words, trailing text, deep nesting.
TEST(JsonReader, RefusesWhatIsNotJson) {
  for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "{\"a\": tru}", "[1.]", "[1e]", "[-]", "[\"open", "{} {}",
                          "[\"\\x\"]", "[\"\\ud800\"]", "[1e999]", "{'a': 1}", "[\"a\nb\"]"}) {
    try {
      parse_json(bad, "scenes.json");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("scenes.json: not JSON at line "), std::string::npos) << e.what();
    }
  }
  try {
    parse_json("[\n1,\n2,\n]", "run.json");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_json(std::string(10000, '['), "deep.json"), InputError);
  EXPECT_THROW(read_json_file(test::scratch_dir("json") + "/absent.json"), InputError);
}

TEST(OutputFolder, CommitMovesAllFilesIntoPlace) {
  const std::string dir = test::scratch_dir("out") + "/result";
  {
    OutputFolder out(dir);
    std::ofstream(out.stage("a.txt")) << "a";
    std::ofstream(out.stage("b.txt")) << "b";
    EXPECT_FALSE(fs::exists(dir + "/a.txt"));
    out.commit();
  }
  EXPECT_TRUE(fs::exists(dir + "/a.txt"));
  EXPECT_TRUE(fs::exists(dir + "/b.txt"));
  EXPECT_EQ(test::count_files(dir), 2);
}

TEST(OutputFolder, FailureLeavesNothingBehind) {
  const std::string parent = test::scratch_dir("out");
  const std::string dir = parent + "/new/deeper";
  try {
    OutputFolder out(dir);
    std::ofstream(out.stage("volume.npy")) << "partial";
    throw InputError("simulated failure mid-run");
  } catch (const InputError&) {
  }
  EXPECT_FALSE(fs::exists(parent + "/new")) << "folders created by a failed run must be removed";
}

TEST(OutputFolder, ExistingFolderIsKeptOnFailure) {
  const std::string dir = test::scratch_dir("out");
  std::ofstream(dir + "/mine.txt") << "user file";
  {
    OutputFolder out(dir);
    std::ofstream(out.stage("volume.npy")) << "partial";
  }  // destroyed without commit
  EXPECT_TRUE(fs::exists(dir + "/mine.txt"));
  EXPECT_EQ(test::count_files(dir), 1);
}

TEST(OutputFolder, UnusableFolderIsAnInputError) {
  const std::string dir = test::scratch_dir("out");
  std::ofstream(dir + "/file") << "x";
  EXPECT_THROW(OutputFolder(dir + "/file"), InputError);        // exists, not a folder
  EXPECT_THROW(OutputFolder(dir + "/file/sub"), InputError);    // parent is a file
  EXPECT_THROW(OutputFolder("/proc/nlos-cannot-create"), InputError);
}

}  // namespace
}  // namespace nlos
