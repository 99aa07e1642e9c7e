// Importing the conventions users have: YCB-Video names with their MATLAB -meta.mat, .npy
// arrays, OpenEXR depth, JSON intrinsics (files made here as the tools write them, and the real
// ones in ../shared/data where there are some).
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <gtest/gtest.h>
#include <half.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error/errors.h"
#include "core/importers/detail/mat_v5.h"
#include "core/importers/import_plan.h"
#include "core/io/exr_depth.h"
#include "core/io/image_io.h"
#include "core/io/recording.h"
#include "tests/core/importers/import_fixtures.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

// ------------------------------------------------ conventions users have (issue 18, item 2)
//
// YCB-Video names with their MATLAB -meta.mat, .npy depth, amplitude and label arrays, OpenEXR
// depth and JSON intrinsics: each on files made here the way the tools that write them do
// (numpy.save, scipy.io.savemat / MATLAB, OpenEXR as ClearGrasp and Blender use it), and on the
// real files in ../shared/data where there are some.

namespace tof {
namespace {

using test_import::DepthStats;
using test_import::expectThrow;
using test_import::generatedSequence;
using test_import::stats;
using test_import::writeText;

// ---- .npy as numpy.save writes it (format 1.0, header padded to 64 bytes)

std::string npyBytes(const std::string& descr, const std::string& shape, const std::string& data) {
  std::string h = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  h.append(64 - (10 + h.size() + 1) % 64, ' ');
  h.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(h.size() & 0xff));
  out.push_back(static_cast<char>(h.size() >> 8));
  return out + h + data;
}

void writeBytes(const std::string& path, const std::string& bytes) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << bytes;
}

template <class T>
void writeNpyAsNumpy(const std::string& path, const cv::Mat& m, const std::string& descr, bool withChannelAxis) {
  fs::create_directories(fs::path(path).parent_path());
  const std::string shape =
      "(" + std::to_string(m.rows) + ", " + std::to_string(m.cols) + (withChannelAxis ? ", 1)" : ")");
  const cv::Mat c = m.clone();
  std::ofstream(path, std::ios::binary) << npyBytes(
      descr, shape, std::string(reinterpret_cast<const char*>(c.data), c.total() * sizeof(T)));
}

// ---- MATLAB level 5 .mat, element by element as scipy.io.savemat (scipy 1.10) writes it

namespace mat {

struct Writer {
  bool bigEndian = false;
  std::string u32(std::uint32_t v) const {
    std::string s(reinterpret_cast<const char*>(&v), 4);
    if (bigEndian) std::reverse(s.begin(), s.end());
    return s;
  }
  // A data element; up to 4 bytes in the small format, as scipy's write_element does.
  std::string element(std::uint32_t type, const std::string& data) const {
    if (data.size() <= 4 && !data.empty())
      return u32(type | static_cast<std::uint32_t>(data.size() << 16)) + data + std::string(4 - data.size(), '\0');
    return u32(type) + u32(static_cast<std::uint32_t>(data.size())) + data +
           std::string((8 - data.size() % 8) % 8, '\0');
  }
  template <class T>
  std::string values(const std::vector<T>& v) const {
    std::string s;
    for (const T& x : v) {
      std::string b(reinterpret_cast<const char*>(&x), sizeof(T));
      if (bigEndian) std::reverse(b.begin(), b.end());
      s += b;
    }
    return s;
  }
  // miMATRIX: array flags (class), dimensions, name, real part (column-major).
  std::string matrix(const std::string& name, const std::vector<std::int32_t>& dims, std::uint32_t cls,
                     std::uint32_t type, const std::string& data) const {
    const std::string body =
        element(6, u32(cls) + u32(0)) + element(5, values(dims)) + element(1, name) + element(type, data);
    return u32(14) + u32(static_cast<std::uint32_t>(body.size())) + body;
  }
  std::string doubles(const std::string& name, const std::vector<std::int32_t>& dims,
                      const std::vector<double>& v) const {
    return matrix(name, dims, 6, 9, values(v));
  }
  // do_compression=True (and MATLAB's -v7 default): each variable zlib-compressed, unpadded.
  std::string compressed(const std::string& element) const {
    uLongf n = compressBound(static_cast<uLong>(element.size()));
    std::string out(n, '\0');
    compress2(reinterpret_cast<Bytef*>(&out[0]), &n, reinterpret_cast<const Bytef*>(element.data()),
              static_cast<uLong>(element.size()), Z_DEFAULT_COMPRESSION);
    out.resize(n);
    return u32(15) + u32(static_cast<std::uint32_t>(n)) + out;
  }
  std::string header(
      const std::string& text = "MATLAB 5.0 MAT-file Platform: posix, Created on: Wed Dec 16 17:57:53 2026") const {
    std::string h = text;
    h.resize(116, '\0');
    h += std::string(8, '\0');  // subsystem data offset
    h += bigEndian ? std::string("\x01\x00MI", 4) : std::string("\x00\x01IM", 4);
    return h;
  }
};

std::string fromHex(const char* hex) {
  std::string out;
  for (const char* p = hex; p[0] && p[1]; p += 2)
    out.push_back(static_cast<char>(std::stoi(std::string(p, 2), nullptr, 16)));
  return out;
}

// scipy 1.10.1, numpy 1.24.2 (Debian 12): everything after the 128-byte header of
//   scipy.io.savemat(f, {'factor_depth': np.array([[10000.0]]), 'intrinsic_matrix': K,
//                        'cls_indexes': np.array([[1.0], [4.0]]), 'i': np.int32(7)})
// with K = [[1066.778, 0, 312.9869], [0, 1067.487, 241.3109], [0, 0, 1]] (YCB-Video's camera), and
// the same with do_compression=True.
const char* kScipyBody =
    "0e000000480000000600000008000000060000000000000005000000080000000100000001000000010000000c00000066616374"
    "6f725f6465707468000000000900000008000000000000000088c3400e0000008800000006000000080000000600000000000000"
    "050000000800000003000000030000000100000010000000696e7472696e7369635f6d61747269780900000048000000273108ac"
    "1cab90400000000000000000000000000000000000000000000000009cc420b0f2ad90400000000000000000c286a757ca8f7340"
    "728a8ee4f2296e40000000000000f03f0e0000005000000006000000080000000600000000000000050000000800000002000000"
    "01000000010000000b000000636c735f696e646578657300000000000900000010000000000000000000f03f0000000000001040"
    "0e0000003000000006000000080000000c0000000000000005000000080000000100000001000000010001006900000005000400"
    "07000000";
const char* kScipyCompressedBody =
    "0f00000032000000789ce3636060f000623620e680d220c00ae53322611e204e4b4c2ec92f8a4f492d28c900a9e384aa03838ec3"
    "0e00ab7307160f0000005a000000789ce3636060e800623620e680d220c00ae533433123100b0071665e4951665e7166727c6e22"
    "9055c10914f3006275438e3532ab273830e000738e286cf8b416217fa86d79f8a9fe6287a2aebe279f34f3a0e21fec01cb6a18e1"
    "0f00000038000000789ce36360600800623620e680d220c00ae53301312314730371724e717c665e4a6a456a31581d27100b30c0"
    "c0077b082de00000d8c806b80f00000025000000789ce36360603000623620e600621e06086085f219e1989121132ccec2c00ea4"
    "01187a00e3";

std::string hexBody(const char* hex) {
  std::string clean;
  for (const char* p = hex; *p; ++p)
    if (*p != ' ') clean.push_back(*p);
  return fromHex(clean.c_str());
}

const std::vector<double> kYcbK = {1066.778, 0, 0, 0, 1067.487, 0, 312.9869, 241.3109, 1};  // column-major

}  // namespace mat

TEST(ImportMatV5, ReadsWhatScipyWritesCompressedOrNot) {
  test::TempDir dir;
  const mat::Writer w;
  // The writer here makes scipy's bytes exactly, so the files made with it below are scipy's too.
  const std::string ours =
      w.doubles("factor_depth", {1, 1}, {10000.0}) + w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK) +
      w.doubles("cls_indexes", {2, 1}, {1.0, 4.0}) + w.matrix("i", {1, 1}, 12, 5, w.values<std::int32_t>({7}));
  ASSERT_EQ(ours, mat::hexBody(mat::kScipyBody));
  const std::string oursCompressed =
      w.compressed(w.doubles("factor_depth", {1, 1}, {10000.0})) +
      w.compressed(w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK)) +
      w.compressed(w.doubles("cls_indexes", {2, 1}, {1.0, 4.0})) +
      w.compressed(w.matrix("i", {1, 1}, 12, 5, w.values<std::int32_t>({7})));
  EXPECT_EQ(oursCompressed, mat::hexBody(mat::kScipyCompressedBody));  // the same zlib, level 6
  writeBytes(dir.str("u.mat"), w.header() + mat::hexBody(mat::kScipyBody));
  writeBytes(dir.str("c.mat"), w.header() + mat::hexBody(mat::kScipyCompressedBody));
  for (const char* f : {"u.mat", "c.mat"}) {
    SCOPED_TRACE(f);
    const auto a =
        importers::readMatArrays(dir.str(f), {"factor_depth", "intrinsic_matrix", "cls_indexes", "i", "absent"});
    ASSERT_EQ(a.size(), 4u);
    EXPECT_EQ(a.at("factor_depth").values, std::vector<double>{10000.0});
    const importers::MatArray& K = a.at("intrinsic_matrix");
    ASSERT_EQ(K.dims, (std::vector<long>{3, 3}));
    EXPECT_EQ(K.at(0, 0), 1066.778);
    EXPECT_EQ(K.at(0, 2), 312.9869);
    EXPECT_EQ(K.at(1, 2), 241.3109);
    EXPECT_EQ(K.at(1, 0), 0.0);
    EXPECT_EQ(a.at("cls_indexes").values, (std::vector<double>{1.0, 4.0}));
    EXPECT_EQ(a.at("i").values, std::vector<double>{7.0});  // int32, in the small element format
  }
}

// MATLAB stores a double array in a smaller integer type when its values fit (factor_depth
// 10000 as uint16), and may write big-endian files; variables not asked for (YCB-Video's
// vertmap, 480x640x3 single) are skipped without being read.
TEST(ImportMatV5, MatlabStorageBigEndianAndSkippedVariables) {
  test::TempDir dir;
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big-endian" : "little-endian");
    mat::Writer w;
    w.bigEndian = big;
    std::vector<float> vertmap(480 * 640 * 3, 0.25f);
    const std::string file = w.header() + w.compressed(w.matrix("vertmap", {480, 640, 3}, 7, 7, w.values(vertmap))) +
                             w.compressed(w.matrix("factor_depth", {1, 1}, 6, 4, w.values<std::uint16_t>({10000}))) +
                             w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK);
    writeBytes(dir.str("m.mat"), file);
    const auto a = importers::readMatArrays(dir.str("m.mat"), {"factor_depth", "intrinsic_matrix"});
    EXPECT_EQ(a.at("factor_depth").values, std::vector<double>{10000.0});
    EXPECT_EQ(a.at("intrinsic_matrix").at(1, 1), 1067.487);
    EXPECT_EQ(importers::readMatArrays(dir.str("m.mat"), {"vertmap"}).at("vertmap").values[12345], 0.25);
  }
}

// Review finding 12: every variable's head was parsed, asked for or not, and a MATLAB object
// (opaque class: string, table, datetime) has no dimensions element, so one made the whole file
// "corrupt"; MatArray::at read outside its values.
TEST(ImportMatV5, MatlabObjectsNotAskedForArePassedOver) {
  test::TempDir dir;
  const mat::Writer w;
  // as MATLAB saves a string: array flags of class 17, the name, the class name, the object's data
  const std::string objectBody = w.element(6, w.u32(17) + w.u32(0)) + w.element(1, "label") + w.element(1, "string") +
                                 w.matrix("", {1, 1}, 13, 6, w.values<std::uint32_t>({3707764736u}));
  const std::string object = w.u32(14) + w.u32(static_cast<std::uint32_t>(objectBody.size())) + objectBody;
  const std::string K = w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK);
  writeBytes(dir.str("u.mat"), w.header() + object + K);
  writeBytes(dir.str("c.mat"), w.header() + w.compressed(object) + w.compressed(K));
  for (const char* f : {"u.mat", "c.mat"}) {
    SCOPED_TRACE(f);
    std::map<std::string, importers::MatArray> a;
    ASSERT_NO_THROW(a = importers::readMatArrays(dir.str(f), {"intrinsic_matrix"}));
    ASSERT_EQ(a.count("intrinsic_matrix"), 1u);
    EXPECT_EQ(a.at("intrinsic_matrix").at(0, 0), 1066.778);
    EXPECT_THROW(a.at("intrinsic_matrix").at(3, 0), InvalidArgumentError);
    EXPECT_THROW(a.at("intrinsic_matrix").at(0, 3), InvalidArgumentError);
    EXPECT_THROW(a.at("intrinsic_matrix").at(-1, 0), InvalidArgumentError);
    try {  // asked for, it is named for what it is
      importers::readMatArrays(dir.str(f), {"label", "intrinsic_matrix"});
      ADD_FAILURE() << "a MATLAB string read as a numeric array";
    } catch (const BadInputError& e) {
      EXPECT_NE(std::string(e.what()).find("variable label"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("MATLAB object"), std::string::npos) << e.what();
    }
  }
}

TEST(ImportMatV5, BrokenFilesAreNamed) {
  test::TempDir dir;
  const mat::Writer w;
  const std::string good = w.header() + w.compressed(w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK)) +
                           w.doubles("factor_depth", {1, 1}, {10000.0});
  writeBytes(dir.str("cut.mat"), good.substr(0, good.size() - 20));
  std::string msg = expectThrow<BadInputError>([&] { importers::readMatArrays(dir.str("cut.mat"), {"factor_depth"}); });
  EXPECT_NE(msg.find("cut.mat"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;

  std::string bad = good;
  bad[128 + 8 + 10] ^= 0x5a;  // inside the zlib stream
  writeBytes(dir.str("corrupt.mat"), bad);
  msg = expectThrow<BadInputError>([&] { importers::readMatArrays(dir.str("corrupt.mat"), {"intrinsic_matrix"}); });
  EXPECT_NE(msg.find("corrupt.mat"), std::string::npos) << msg;

  writeBytes(
      dir.str("hdf5.mat"),
      w.header("MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2018 HDF5 schema 1.00 ."));
  msg = expectThrow<UnsupportedFormatError>([&] { importers::readMatArrays(dir.str("hdf5.mat"), {"factor_depth"}); });
  EXPECT_NE(msg.find("v7.3"), std::string::npos) << msg;

  writeBytes(dir.str("text.mat"), std::string(200, 'x'));
  EXPECT_THROW(importers::readMatArrays(dir.str("text.mat"), {"factor_depth"}), UnsupportedFormatError);

  // A struct (class 2) where a number was asked for: field name length 32, one field "a".
  const std::string structure = w.header() + w.matrix("factor_depth", {1, 1}, 2, 5, w.values<std::int32_t>({32}));
  writeBytes(dir.str("struct.mat"), structure);
  msg = expectThrow<BadInputError>([&] { importers::readMatArrays(dir.str("struct.mat"), {"factor_depth"}); });
  EXPECT_NE(msg.find("struct.mat"), std::string::npos) << msg;
  EXPECT_NE(msg.find("is a struct"), std::string::npos) << msg;
}

// ---- YCB-Video: data/0000/000001-color.png, -depth.png (uint16, value / factor_depth = m),
// -label.png (class indices), -meta.mat (compressed, as MATLAB saved the dataset's), -box.txt

std::string ycbFolder(const test::TempDir& dir, int frames, double lastFactorDepth = 10000) {
  const std::string src = dir.str("0000");
  fs::create_directories(src);
  const mat::Writer w;
  for (int i = 1; i <= frames; ++i) {
    char key[16];
    std::snprintf(key, sizeof key, "%06d", i);
    cv::Mat depth(48, 64, CV_16UC1), colour(48, 64, CV_8UC3, cv::Scalar(40, 80, 120)),
        label(48, 64, CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < 48; ++v)
      for (int u = 0; u < 64; ++u) depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(8000 + 10 * u + i);
    depth.at<std::uint16_t>(0, 0) = 0;
    label(cv::Rect(10, 10, 8, 8)).setTo(1);
    label(cv::Rect(30, 20, 6, 6)).setTo(14);
    cv::imwrite(src + "/" + key + "-depth.png", depth);
    cv::imwrite(src + "/" + key + "-color.png", colour);
    cv::imwrite(src + "/" + key + "-label.png", label);
    writeText(src + "/" + key + "-box.txt", "002_master_chef_can 10 10 18 18\n");
    std::vector<float> vertmap(48 * 64 * 3, 0.01f);
    const double factor = i == frames ? lastFactorDepth : 10000;
    writeBytes(src + "/" + key + "-meta.mat",
               w.header() + w.compressed(w.doubles("cls_indexes", {2, 1}, {1, 14})) +
                   w.compressed(w.doubles("factor_depth", {1, 1}, {factor})) +
                   w.compressed(w.doubles("intrinsic_matrix", {3, 3}, mat::kYcbK)) +
                   w.compressed(w.doubles("poses", {3, 4, 2}, std::vector<double>(24, 0.5))) +
                   w.compressed(w.matrix("vertmap", {48, 64, 3}, 7, 7, w.values(vertmap))));
  }
  return src;
}

TEST(Import, YcbVideoNamesAndMetaMatNeedNoPatterns) {
  test::TempDir dir;
  const std::string src = ycbFolder(dir, 3);
  const importers::ImportPlan plan = importers::planImport(src);
  EXPECT_EQ(plan.format, "images");
  ASSERT_EQ(plan.frames.size(), 3u);
  EXPECT_EQ(fs::path(plan.frames[1].depth).filename().string(), "000002-depth.png");
  EXPECT_EQ(fs::path(plan.frames[1].colour).filename().string(), "000002-color.png");
  EXPECT_EQ(fs::path(plan.frames[1].labels).filename().string(), "000002-label.png");
  EXPECT_EQ(fs::path(plan.frames[1].meta).filename().string(), "000002-meta.mat");
  EXPECT_DOUBLE_EQ(plan.depth.metresPerUnit, 1e-4);  // 1 / factor_depth
  const Intrinsics k = plan.info.rig.tof.intrinsics();
  EXPECT_EQ(k.fx, 1066.778);
  EXPECT_EQ(k.fy, 1067.487);
  EXPECT_EQ(k.cx, 312.9869);
  EXPECT_EQ(k.cy, 241.3109);
  EXPECT_NE(plan.intrinsicsSource.find("000001-meta.mat"), std::string::npos) << plan.intrinsicsSource;
  ASSERT_TRUE(plan.info.hasGroundTruth);
  const auto c1 = plan.info.classes.idOf("class 1"), c14 = plan.info.classes.idOf("class 14");
  ASSERT_TRUE(c1 && c14);
  const io::Frame f = importers::loadImportedFrame(plan, 1);
  EXPECT_FLOAT_EQ(f.depth.at<float>(5, 20), (8000 + 200 + 2) * 1e-4f);
  EXPECT_TRUE(std::isnan(f.depth.at<float>(0, 0)));
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(12, 12), *c1);
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(22, 32), *c14);
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(40, 60), labels::kUnlabelled);
  ASSERT_EQ(f.colour.size(), 1u);
  importers::importRecording(plan, dir.str("out"));
  EXPECT_EQ(io::RecordingReader(dir.str("out")).frameCount(), 3);
}

TEST(ImportBadInput, YcbMetaMatWithAnotherDepthScaleIsNamed) {
  test::TempDir dir;
  const std::string src = ycbFolder(dir, 3, 5000);
  const std::string msg = expectThrow<BadInputError>([&] { importers::planImport(src); });
  EXPECT_NE(msg.find("000003-meta.mat"), std::string::npos) << msg;
  EXPECT_NE(msg.find("factor_depth"), std::string::npos) << msg;
}

TEST(ImportBadInput, MixedNamingConventionsAreRefusedNamingBothFiles) {
  test::TempDir dir;
  cv::Mat d(24, 32, CV_16UC1, cv::Scalar(1000));
  fs::create_directories(dir.str("src/depth"));
  cv::imwrite(dir.str("src/000001-depth.png"), d);
  cv::imwrite(dir.str("src/depth/000002.png"), d);
  const std::string msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str("src")); });
  EXPECT_NE(msg.find("mixed naming conventions"), std::string::npos) << msg;
  EXPECT_NE(msg.find("000001-depth.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("depth/000002.png"), std::string::npos) << msg;
  EXPECT_EQ(test::listFiles(dir.path()).size(), 2u);  // nothing written
  // Label images in two conventions too.
  test::TempDir dir2;
  const std::string src = generatedSequence(dir2, 2);
  cv::Mat l(120, 160, CV_8UC1, cv::Scalar(1));
  fs::create_directories(src + "/labels");
  cv::imwrite(src + "/labels/00000.png", l);
  cv::imwrite(src + "/00001_label.png", l);
  const std::string msg2 = expectThrow<BadInputError>([&] { importers::planImport(src); });
  EXPECT_NE(msg2.find("label images named both"), std::string::npos) << msg2;
}

// ---- .npy depth, amplitude and labels, JSON intrinsics

TEST(Import, NpyDepthAmplitudeAndLabelArraysWithJsonIntrinsics) {
  test::TempDir dir;
  // Dex-Net style: depth_0.npy float32 H x W x 1 metres, ir_0.npy uint16, labels as int64
  // (numpy's default integer), intrinsics {"fx", "fy", "x_offset", "y_offset"}.
  const std::string a = dir.str("a");
  for (int i = 0; i < 2; ++i) {
    cv::Mat depth(30, 40, CV_32FC1, cv::Scalar(0.75f + 0.25f * i)), ir(30, 40, CV_16UC1, cv::Scalar(20000 + i));
    depth.at<float>(3, 4) = 0;
    std::vector<std::int64_t> labels(30 * 40, 0);
    labels[5 * 40 + 6] = 2;
    const std::string n = std::to_string(i);
    writeNpyAsNumpy<float>(a + "/depth_" + n + ".npy", depth, "<f4", true);
    writeNpyAsNumpy<std::uint16_t>(a + "/ir_" + n + ".npy", ir, "<u2", true);
    writeBytes(
        a + "/label_" + n + ".npy",
        npyBytes("<i8", "(30, 40)", std::string(reinterpret_cast<const char*>(labels.data()), labels.size() * 8)));
  }
  writeText(a + "/intrinsics.json",
            R"({"fx": 300.5, "fy": 301.5, "x_offset": 19.5, "y_offset": 14.5, "width": 40, "height": 30})");
  importers::ImportOptions o;
  o.labelPattern = "label_*.npy";
  const importers::ImportPlan plan = importers::planImport(a, o);
  ASSERT_EQ(plan.frames.size(), 2u);
  EXPECT_TRUE(plan.info.hasAmplitude);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().fx, 300.5);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().cx, 19.5);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().cy, 14.5);
  EXPECT_NE(plan.intrinsicsSource.find("x_offset"), std::string::npos) << plan.intrinsicsSource;
  const io::Frame f = importers::loadImportedFrame(plan, 1);
  EXPECT_FLOAT_EQ(f.depth.at<float>(10, 10), 1.0f);
  EXPECT_TRUE(std::isnan(f.depth.at<float>(3, 4)));
  EXPECT_EQ(f.amplitude.at<std::uint16_t>(10, 10), 20001);
  EXPECT_EQ(f.groundTruth.at<std::uint16_t>(5, 6), *plan.info.classes.idOf("class 2"));

  // depth/*.npy uint16 millimetres H x W, labels/*.npy uint8, intrinsics {"fx", "fy", "cx", "cy"}.
  const std::string b = dir.str("b");
  cv::Mat mm(30, 40, CV_16UC1, cv::Scalar(1234)), lab(30, 40, CV_8UC1, cv::Scalar(3));
  writeNpyAsNumpy<std::uint16_t>(b + "/depth/00000.npy", mm, "<u2", false);
  writeNpyAsNumpy<std::uint8_t>(b + "/labels/00000.npy", lab, "|u1", false);
  writeText(b + "/intrinsics.json", R"({"fx": 310, "fy": 311, "cx": 20, "cy": 15})");
  const importers::ImportPlan pb = importers::planImport(b);
  EXPECT_EQ(pb.info.rig.tof.intrinsics().fy, 311.0);
  EXPECT_NE(pb.intrinsicsSource.find("cx, cy"), std::string::npos) << pb.intrinsicsSource;
  const io::Frame fb = importers::loadImportedFrame(pb, 0);
  EXPECT_FLOAT_EQ(fb.depth.at<float>(0, 0), 1.234f);

  // The same frame with a flat YAML camera file as ClearGrasp writes it (comments, xres / yres).
  fs::remove(b + "/intrinsics.json");
  writeText(b + "/camera_intrinsics.yaml",
            "# Camera Intrinsic Parameters\ncamera_name: 'D435'\nxres: 40           # Image Width\nyres: 30\n"
            "fx: 312             # Focal length in pixels along width\nfy: 313\ncx: 21.5\ncy: 14\n");
  const importers::ImportPlan pc = importers::planImport(b);
  EXPECT_EQ(pc.info.rig.tof.intrinsics().fx, 312.0);
  EXPECT_EQ(pc.info.rig.tof.intrinsics().fy, 313.0);
  EXPECT_EQ(pc.info.rig.tof.intrinsics().cx, 21.5);
  EXPECT_NE(pc.intrinsicsSource.find("YAML"), std::string::npos) << pc.intrinsicsSource;
  // One that gives another image size than the frames' is refused, naming the file.
  writeText(b + "/camera_intrinsics.yaml", "xres: 1280\nyres: 720\nfx: 921\nfy: 921\ncx: 642\ncy: 359\n");
  const std::string msg = expectThrow<BadInputError>([&] { importers::planImport(b); });
  EXPECT_NE(msg.find("camera_intrinsics.yaml"), std::string::npos) << msg;
}

TEST(ImportBadInput, NpyOfWrongDtypeOrShapeIsNamedBeforeAnythingIsWritten) {
  test::TempDir dir;
  cv::Mat rgb(30, 40, CV_32FC3, cv::Scalar(1, 1, 1)), bytes(30, 40, CV_8UC1, cv::Scalar(7)),
      ok(30, 40, CV_32FC1, cv::Scalar(1));
  {
    const std::string path = dir.str("shape/depth_0.npy");
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path, std::ios::binary)
        << npyBytes("<f4", "(30, 40, 3)", std::string(reinterpret_cast<const char*>(rgb.data), rgb.total() * 12));
    const std::string msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str("shape")); });
    EXPECT_NE(msg.find("depth_0.npy"), std::string::npos) << msg;
    EXPECT_NE(msg.find("shape (30, 40, 3)"), std::string::npos) << msg;
  }
  writeNpyAsNumpy<std::uint8_t>(dir.str("dtype/depth_0.npy"), bytes, "|u1", false);
  std::string msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str("dtype")); });
  EXPECT_NE(msg.find("depth_0.npy"), std::string::npos) << msg;
  EXPECT_NE(msg.find("uint8"), std::string::npos) << msg;
  // The third frame's depth is uint8: the import stops on it and leaves nothing behind.
  for (int i = 0; i < 2; ++i)
    writeNpyAsNumpy<float>(dir.str("late/depth_" + std::to_string(i) + ".npy"), ok, "<f4", true);
  writeNpyAsNumpy<std::uint8_t>(dir.str("late/depth_2.npy"), bytes, "|u1", true);
  const importers::ImportPlan plan = importers::planImport(dir.str("late"));
  msg = expectThrow<BadInputError>([&] { importers::importRecording(plan, dir.str("out")); });
  EXPECT_NE(msg.find("depth_2.npy"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir.str("out")));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".out.partial"), std::string::npos) << "staging left behind";
  // A label array of floats.
  writeNpyAsNumpy<float>(dir.str("labels/depth_0.npy"), ok, "<f4", false);
  writeNpyAsNumpy<float>(dir.str("labels/label_0.npy"), ok, "<f4", false);
  importers::ImportOptions o;
  o.labelPattern = "label_*.npy";
  msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str("labels"), o); });
  EXPECT_NE(msg.find("label_0.npy"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer class indices"), std::string::npos) << msg;
}

// ---- OpenEXR depth

// Channels written through the OpenEXR library as the tools do, from float planes: as floats,
// or as half floats the way ClearGrasp's exr_saver stores depth (ndarr.astype(np.float16)).
void writeExr(const std::string& path, const std::vector<std::pair<std::string, cv::Mat>>& channels,
              Imf::PixelType type, Imf::Compression compression = Imf::ZIP_COMPRESSION) {
  fs::create_directories(fs::path(path).parent_path());
  const cv::Mat& first = channels.front().second;
  Imf::Header header(first.cols, first.rows);
  header.compression() = compression;
  Imf::FrameBuffer frame;
  std::vector<std::vector<half>> halves;
  halves.reserve(channels.size());
  for (const auto& [name, m] : channels) {
    header.channels().insert(name, Imf::Channel(type));
    if (type == Imf::HALF) {
      halves.emplace_back(m.begin<float>(), m.end<float>());
      frame.insert(name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.back().data()), sizeof(half),
                                    sizeof(half) * static_cast<size_t>(m.cols)));
    } else {
      frame.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(m.data), sizeof(float), m.step[0]));
    }
  }
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(frame);
  file.writePixels(first.rows);
}

cv::Mat slantedDepth(int w, int h) {
  cv::Mat d(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      d.at<float>(v, u) = 0.6f + 0.01f * static_cast<float>(u) + 0.001f * static_cast<float>(v);
  d(cv::Rect(5, 5, 6, 4)).setTo(0);  // a hole, as the D435 leaves on transparent objects
  return d;
}

TEST(Import, ExrDepthAsClearGraspBlenderAndOpenCvWriteIt) {
  test::TempDir dir;
  const cv::Mat d = slantedDepth(40, 30);
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    // ClearGrasp (api/utils.py exr_saver): depth three times, R, G and B, half floats, ZIP.
    writeExr(dir.str("cleargrasp/depth/" + n + ".exr"), {{"R", d}, {"G", d}, {"B", d}}, Imf::HALF);
    // Blender's multilayer EXR: the Z pass in ViewLayer.Depth.Z (float), 1e10 where nothing was hit.
    cv::Mat z = d.clone();
    z(cv::Rect(0, 0, 40, 2)).setTo(1e10f);
    const cv::Mat grey(30, 40, CV_32FC1, cv::Scalar(0.5f));
    writeExr(dir.str("blender/" + n + "_depth.exr"),
             {{"ViewLayer.Combined.R", grey},
              {"ViewLayer.Combined.G", grey},
              {"ViewLayer.Combined.B", grey},
              {"ViewLayer.Depth.Z", z}},
             Imf::FLOAT);
    // cv2.imwrite of a one-channel float image: channel Y.
    writeExr(dir.str("opencv/depth_" + n + ".exr"), {{"Y", d}}, Imf::FLOAT, Imf::PIZ_COMPRESSION);
  }
  const importers::ImportPlan cg = importers::planImport(dir.str("cleargrasp"));
  ASSERT_EQ(cg.frames.size(), 2u);
  EXPECT_NE(
      std::find(cg.notes.begin(), cg.notes.end(), "depth images are OpenEXR, channel R (= G = B): read as metres"),
      cg.notes.end());
  const io::Frame f = importers::loadImportedFrame(cg, 0);
  EXPECT_NEAR(f.depth.at<float>(20, 30), d.at<float>(20, 30), 0.0005);  // half float: 11 bits
  EXPECT_TRUE(std::isnan(f.depth.at<float>(6, 6)));

  const importers::ImportPlan bl = importers::planImport(dir.str("blender"));
  EXPECT_EQ(bl.frames.size(), 2u);
  const io::Frame fbl = importers::loadImportedFrame(bl, 1);
  EXPECT_FLOAT_EQ(fbl.depth.at<float>(20, 30), d.at<float>(20, 30));
  EXPECT_TRUE(std::isnan(fbl.depth.at<float>(0, 10)));  // 1e10: no surface
  EXPECT_EQ(io::readExrDepth(bl.frames[0].depth).channel, "ViewLayer.Depth.Z");

  const importers::ImportPlan ocv = importers::planImport(dir.str("opencv"));
  EXPECT_FLOAT_EQ(importers::loadImportedFrame(ocv, 0).depth.at<float>(29, 39), d.at<float>(29, 39));
  EXPECT_EQ(io::readExrDepth(ocv.frames[0].depth).channel, "Y");
}

TEST(ImportBadInput, ExrWithoutADepthChannelIsNamed) {
  test::TempDir dir;
  const cv::Mat d = slantedDepth(40, 30), other = d * 0.5;
  // Surface normals (ClearGrasp's *-normals.exr are of this kind): R, G and B differ.
  writeExr(dir.str("normals/depth/0.exr"), {{"R", d}, {"G", other}, {"B", d}}, Imf::HALF);
  std::string msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str("normals")); });
  EXPECT_NE(msg.find("depth/0.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not depth"), std::string::npos) << msg;
  // Only position and alpha channels.
  writeExr(dir.str("none/depth/0.exr"), {{"A", d}, {"P.X", d}, {"P.Y", d}}, Imf::FLOAT);
  msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str("none")); });
  EXPECT_NE(msg.find("depth/0.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no depth channel (it has A, P.X, P.Y)"), std::string::npos) << msg;
  // Cut short.
  writeExr(dir.str("cut/depth/0.exr"), {{"Z", d}}, Imf::FLOAT);
  fs::resize_file(dir.str("cut/depth/0.exr"), fs::file_size(dir.str("cut/depth/0.exr")) / 2);
  msg = expectThrow<BadInputError>([&] { importers::planImport(dir.str("cut")); });
  EXPECT_NE(msg.find("depth/0.exr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("corrupt"), std::string::npos) << msg;
}

// ---- real data

// ../shared/data/cleargrasp_d435_exr/d435: four real D435 frames, *-transparent-depth-img.exr
// (half R = G = B, metres, 0 = invalid; the README: 13-49 % zeros), *-transparent-rgb-img.jpg,
// *-mask.png (255 = transparent object) and camera_intrinsics.yaml (921, 921, 642, 359).
TEST(Import, ClearGraspD435ExrFramesWithTheirMasks) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("cleargrasp_d435_exr/d435/000000080-transparent-depth-img.exr", folder);
  folder = fs::path(folder).parent_path().string();
  // The dataset's folder as it comes (frames in d435/): detected, with camera_intrinsics.yaml's
  // fx = fy = 921, cx 642, cy 359 and the masks as "transparent object", without any option.
  const importers::ImportPlan detected = importers::planImport(fs::path(folder).parent_path().string());
  EXPECT_EQ(detected.format, "cleargrasp");
  EXPECT_EQ(detected.info.rig.tof.intrinsics().fx, 921);
  EXPECT_EQ(detected.info.rig.tof.intrinsics().cx, 642);
  EXPECT_NE(detected.intrinsicsSource.find("camera_intrinsics.yaml"), std::string::npos) << detected.intrinsicsSource;
  EXPECT_NE(importers::describePlan(detected).find("metres (OpenEXR float)"), std::string::npos);
  importers::ImportOptions o;
  o.depthPattern = "*-transparent-depth-img.exr";
  o.colourPattern = "*-transparent-rgb-img.jpg";
  o.labelPattern = "*-mask.png";
  const importers::ImportPlan plan = importers::planImport(folder, o);
  ASSERT_EQ(plan.frames.size(), 4u);
  EXPECT_EQ(plan.frames.front().depth, detected.frames.front().depth);
  EXPECT_EQ(plan.info.rig.tof.width(), 1280);
  EXPECT_EQ(plan.info.rig.tof.height(), 720);
  ASSERT_TRUE(plan.info.classes.idOf("transparent object"));
  const std::uint16_t object = *plan.info.classes.idOf("transparent object");
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(plan.frames[static_cast<size_t>(i)].depth);
    const io::Frame f = importers::loadImportedFrame(plan, i);
    const DepthStats s = stats(f.depth);
    EXPECT_GT(s.validFraction, 0.51);  // at most 49 % zeros
    EXPECT_LT(s.validFraction, 0.87);  // at least 13 %
    EXPECT_GT(s.min, 0.2);
    EXPECT_LT(s.max, 2.0);
    EXPECT_GT(cv::countNonZero(f.groundTruth == object), 0.03 * 1280 * 720);
    std::printf("%s: valid %.3f, %.3f..%.3f m, median %.3f m\n",
                fs::path(plan.frames[static_cast<size_t>(i)].depth).filename().c_str(), s.validFraction, s.min, s.max,
                s.median);
    // OpenCV's own EXR codec (where it reads EXR) gives the same numbers in its three channels.
    cv::Mat viaOpenCv;
    try {
      viaOpenCv = cv::imread(plan.frames[static_cast<size_t>(i)].depth, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
    }
    if (viaOpenCv.type() == CV_32FC3) {
      std::vector<cv::Mat> bgr;
      cv::split(viaOpenCv, bgr);
      EXPECT_EQ(cv::norm(bgr[2], io::readExrDepth(plan.frames[static_cast<size_t>(i)].depth).depth, cv::NORM_INF), 0.0);
    }
  }
  // The opaque replicas' depth (the same views) has far fewer holes.
  o.depthPattern = "*-opaque-depth-img.exr";
  o.colourPattern = "*-opaque-rgb-img.jpg";
  const importers::ImportPlan opaque = importers::planImport(folder, o);
  ASSERT_EQ(opaque.frames.size(), 4u);
  EXPECT_GT(stats(importers::loadImportedFrame(opaque, 0).depth).validFraction,
            stats(importers::loadImportedFrame(plan, 0).depth).validFraction);
}

// ../shared/data/kinect2_tof_frame_npy: depth_0.npy (float32 424x512x1 metres), ir_0.npy
// (uint16) and color_0.png, with kinect2_overhead_ir.intr (512x424) beside
// kinect2_overhead_color.intr (no size): no patterns and no intrinsics given.
TEST(Import, Kinect2NpyFrameNeedsNoPatterns) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("kinect2_tof_frame_npy/depth_0.npy", folder);
  folder = fs::path(folder).parent_path().string();
  const importers::ImportPlan plan = importers::planImport(folder);
  ASSERT_EQ(plan.frames.size(), 1u);
  EXPECT_TRUE(plan.info.hasAmplitude);
  EXPECT_EQ(plan.info.rig.tof.width(), 512);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().fx, 364.4201, 1e-4);
  EXPECT_NEAR(plan.info.rig.tof.intrinsics().cy, 199.5674, 1e-4);
  EXPECT_NE(plan.intrinsicsSource.find("kinect2_overhead_ir.intr"), std::string::npos) << plan.intrinsicsSource;
  const io::Frame f = importers::loadImportedFrame(plan, 0);
  const DepthStats s = stats(f.depth);
  EXPECT_NEAR(s.validFraction, 0.915, 0.001);  // the README's 91.5 %
  EXPECT_NEAR(s.max, 1.4913, 1e-4);            // numpy: 1.491333
  EXPECT_NEAR(s.min, 0.5000, 1e-4);            // numpy: 0.5000233
  EXPECT_EQ(f.amplitude.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(f.amplitude == 65535) > 0, true);  // saturated specks
  ASSERT_EQ(f.colour.size(), 1u);
  std::printf("kinect2 depth_0.npy: valid %.4f, %.4f..%.4f m, median %.4f m\n", s.validFraction, s.min, s.max,
              s.median);
}

// ../shared/data/phoxi_clutter_npy/phoxi: five PhoXi frames, depth_i.npy (float32 386x516x1
// metres), color_i.png at 2x, segmask_i.png (255 = object) and phoxi.intr; numpy gives valid
// fractions 0.676-0.686 and depth 0.313-1.543 m over the five.
TEST(Import, PhoxiNpyFramesWithSegmasks) {
  std::string folder;
  TOF_REQUIRE_SHARED_DATA("phoxi_clutter_npy/phoxi/depth_0.npy", folder);
  folder = fs::path(folder).parent_path().string();
  const importers::ImportPlan plan = importers::planImport(folder);
  ASSERT_EQ(plan.frames.size(), 5u);
  EXPECT_EQ(plan.info.rig.tof.width(), 516);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().fx, 552.5);
  EXPECT_EQ(plan.info.rig.tof.intrinsics().cy, 191.75);
  ASSERT_EQ(plan.info.rig.colour.size(), 1u);
  EXPECT_EQ(plan.info.rig.colour[0].camera.width(), 1032);
  ASSERT_TRUE(plan.info.classes.idOf("object") && plan.info.classes.idOf("background"));
  double lo = 10, hi = 0;
  for (int i = 0; i < 5; ++i) {
    const io::Frame f = importers::loadImportedFrame(plan, i);
    const DepthStats s = stats(f.depth);
    EXPECT_GT(s.validFraction, 0.676);
    EXPECT_LT(s.validFraction, 0.686);
    lo = std::min(lo, s.min);
    hi = std::max(hi, s.max);
    EXPECT_GT(cv::countNonZero(f.groundTruth == *plan.info.classes.idOf("object")), 1000);
  }
  EXPECT_NEAR(lo, 0.3131, 1e-4);
  EXPECT_NEAR(hi, 1.5432, 1e-4);
}

}  // namespace
}  // namespace tof
