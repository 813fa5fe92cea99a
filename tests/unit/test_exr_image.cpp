// EXR write and read back (values and metadata), half output, and that a failed write leaves no file.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "engine/io/exr_image.h"

namespace rt {
namespace {

std::filesystem::path tempDir(const char* tag) {
    auto dir = std::filesystem::temp_directory_path() / (std::string("rendertool-exr-") + tag + "-" +
                                                         std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

RgbaImage gradient(int w, int h) {
    RgbaImage img{w, h, std::vector<float>(static_cast<size_t>(w) * h * 4)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = img.pixel(x, y);
            p[0] = x * 0.25f;
            p[1] = y * 1.5f;
            p[2] = 1000.0f + x * y;  // large values survive float channels exactly
            p[3] = 1.0f;
        }
    return img;
}

TEST(ExrImage, FloatRoundTripIsExactAndKeepsMetadata) {
    auto dir = tempDir("float");
    RgbaImage img = gradient(7, 5);
    writeExr(dir / "a.exr", img, ExrPixelType::Float, {{"rendertool/version", "v1"}, {"rendertool/device", "dev"}});
    ExrMetadata meta;
    RgbaImage back = readExr(dir / "a.exr", &meta);
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.rgba, img.rgba);
    bool foundVersion = false, foundDevice = false;
    for (const auto& [k, v] : meta) {
        foundVersion |= (k == "rendertool/version" && v == "v1");
        foundDevice |= (k == "rendertool/device" && v == "dev");
    }
    EXPECT_TRUE(foundVersion && foundDevice);
    // Nothing but the target is left in the directory: the temporary sibling was renamed.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, HalfRoundTripWithinHalfPrecision) {
    auto dir = tempDir("half");
    RgbaImage img = gradient(4, 3);
    writeExr(dir / "h.exr", img, ExrPixelType::Half, {});
    RgbaImage back = readExr(dir / "h.exr");
    ASSERT_EQ(back.rgba.size(), img.rgba.size());
    for (size_t i = 0; i < img.rgba.size(); ++i) EXPECT_NEAR(back.rgba[i], img.rgba[i], 1e-3 * std::abs(img.rgba[i]) + 1e-3);
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, FailedWriteLeavesNoFileAndKeepsTheOldOne) {
    auto dir = tempDir("fail");
    EXPECT_THROW(writeExr(dir / "missing-dir" / "x.exr", gradient(2, 2), ExrPixelType::Float, {}), std::runtime_error);
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    // A bad image must not replace an existing file.
    writeExr(dir / "keep.exr", gradient(2, 2), ExrPixelType::Float, {});
    RgbaImage broken{3, 3, std::vector<float>(5)};
    EXPECT_THROW(writeExr(dir / "keep.exr", broken, ExrPixelType::Float, {}), std::runtime_error);
    EXPECT_EQ(readExr(dir / "keep.exr").width, 2);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, ReadOfGarbageIsOneClearError) {
    auto dir = tempDir("garbage");
    { std::FILE* f = std::fopen((dir / "g.exr").c_str(), "wb"); std::fputs("not an exr", f); std::fclose(f); }
    try {
        readExr(dir / "g.exr");
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("g.exr"), std::string::npos);
    }
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, OutputPathChecks) {
    auto dir = tempDir("paths");
    EXPECT_EQ(checkOutputPath(dir / "ok.exr"), "");
    EXPECT_NE(checkOutputPath(dir / "nope" / "x.exr").find("does not exist"), std::string::npos);
    EXPECT_NE(checkOutputPath(dir / "x.png").find(".exr"), std::string::npos);
    std::filesystem::create_directories(dir / "d.exr");
    EXPECT_NE(checkOutputPath(dir / "d.exr").find("is a directory"), std::string::npos);
    if (::geteuid() != 0) {  // root can write anywhere
        std::filesystem::create_directories(dir / "ro");
        ::chmod((dir / "ro").c_str(), 0555);
        EXPECT_NE(checkOutputPath(dir / "ro" / "x.exr").find("not writable"), std::string::npos);
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rt
