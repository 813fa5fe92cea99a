// EXR write and read back (values and metadata), half output, that a failed write leaves no file, and AOV
// layers by the EXR naming convention (albedo.R, normal.X, depth.Z) beside the beauty.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <ImfChannelList.h>
#include <ImfInputFile.h>
#include <ImfStandardAttributes.h>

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

// The three AOVs the path tracer writes, with values that differ per pixel, channel and layer, and that
// need full float precision (so a mixed-up stride or channel shows as a mismatch).
std::vector<ExrLayer> aovLayers(int w, int h) {
    std::vector<ExrLayer> layers = {
        {"albedo", {"R", "G", "B"}, {}}, {"normal", {"X", "Y", "Z"}, {}}, {"depth", {"Z"}, {}}};
    for (size_t l = 0; l < layers.size(); ++l) {
        ExrLayer& layer = layers[l];
        const size_t n = layer.channels.size();
        layer.values.resize(static_cast<size_t>(w) * h * n);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (size_t c = 0; c < n; ++c)
                    layer.values[(static_cast<size_t>(y) * w + x) * n + c] = static_cast<float>(l + 1) * 100.0f +
                                                                             static_cast<float>(c) * 10.0f + x +
                                                                             y * 0.125f + 1.0f / 3.0f;
    }
    return layers;
}

TEST(ExrImage, LayersRoundTripExactlyInFloatWithConventionalNames) {
    auto dir = tempDir("layers-float");
    RgbaImage img = gradient(6, 4);
    std::vector<ExrLayer> layers = aovLayers(6, 4);
    writeExr(dir / "l.exr", img, ExrPixelType::Float, {{"rendertool/version", "v1"}}, layers);

    std::vector<std::string> names = readExrChannelNames(dir / "l.exr");
    EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "G", "R", "albedo.B", "albedo.G", "albedo.R", "depth.Z",
                                               "normal.X", "normal.Y", "normal.Z"}));
    // The beauty reads back as before, unaffected by the layers beside it.
    ExrMetadata meta;
    EXPECT_EQ(readExr(dir / "l.exr", &meta).rgba, img.rgba);
    ASSERT_FALSE(meta.empty());
    EXPECT_EQ(meta[0], (std::pair<std::string, std::string>{"rendertool/version", "v1"}));
    for (const ExrLayer& layer : layers) {
        ExrLayer back = readExrLayer(dir / "l.exr", layer.name);
        EXPECT_EQ(back.name, layer.name);
        EXPECT_EQ(back.channels, layer.channels) << layer.name;  // R, G, B and X, Y, Z: not EXR's sorted order
        EXPECT_EQ(back.values, layer.values) << layer.name;
    }
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, LayersInHalfAreHalfAndWithinHalfPrecision) {
    auto dir = tempDir("layers-half");
    std::vector<ExrLayer> layers = aovLayers(5, 3);
    writeExr(dir / "h.exr", gradient(5, 3), ExrPixelType::Half, {}, layers);
    Imf::InputFile file((dir / "h.exr").c_str());
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it)
        EXPECT_EQ(it.channel().type, Imf::HALF) << it.name();
    for (const ExrLayer& layer : layers) {
        ExrLayer back = readExrLayer(dir / "h.exr", layer.name);
        ASSERT_EQ(back.values.size(), layer.values.size());
        for (size_t i = 0; i < layer.values.size(); ++i)
            EXPECT_NEAR(back.values[i], layer.values[i], std::abs(layer.values[i]) * 1e-3) << layer.name << " " << i;
    }
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, HeaderCarriesRec709Chromaticities) {
    auto dir = tempDir("chroma");
    writeExr(dir / "c.exr", gradient(2, 2), ExrPixelType::Float, {});
    Imf::InputFile file((dir / "c.exr").c_str());
    ASSERT_TRUE(Imf::hasChromaticities(file.header()));
    const Imf::Chromaticities& c = Imf::chromaticities(file.header());
    // ITU-R BT.709: red (0.64, 0.33), green (0.30, 0.60), blue (0.15, 0.06), white D65 (0.3127, 0.3290).
    EXPECT_FLOAT_EQ(c.red.x, 0.64f);
    EXPECT_FLOAT_EQ(c.green.y, 0.60f);
    EXPECT_FLOAT_EQ(c.blue.x, 0.15f);
    EXPECT_FLOAT_EQ(c.white.x, 0.3127f);
    EXPECT_FLOAT_EQ(c.white.y, 0.3290f);
    // A typed attribute is not a string one: readExr's metadata holds only what was given.
    ExrMetadata meta;
    readExr(dir / "c.exr", &meta);
    EXPECT_TRUE(meta.empty());
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, BadLayersAreRefusedBeforeAnyFileIsWritten) {
    auto dir = tempDir("badlayers");
    auto expectRefused = [&](std::vector<ExrLayer> layers, const std::string& why) {
        try {
            writeExr(dir / "x.exr", gradient(3, 2), ExrPixelType::Float, {}, layers);
            ADD_FAILURE() << "accepted a layer that " << why;
        } catch (const std::runtime_error& e) {
            EXPECT_NE(std::string(e.what()).find("x.exr"), std::string::npos) << e.what();
        }
        EXPECT_TRUE(std::filesystem::is_empty(dir)) << why;
    };
    const std::vector<float> six(6, 1.0f);
    expectRefused({{"depth", {"Z"}, std::vector<float>(5)}}, "is one value short");
    expectRefused({{"albedo", {"R", "G", "B"}, six}}, "has a third of its values");
    expectRefused({{"", {"Z"}, six}}, "has no name");
    expectRefused({{"a.b", {"Z"}, six}}, "has a '.' in its name");
    expectRefused({{"depth", {"Z"}, six}, {"depth", {"Z"}, six}}, "is given twice");
    expectRefused({{"depth", {}, {}}}, "has no channels");
    expectRefused({{"pair", {"X", "X"}, std::vector<float>(12)}}, "names a channel twice");
    expectRefused({{"depth", {"Z."}, six}}, "has a '.' in a channel name");
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, ReadingAMissingLayerNamesIt) {
    auto dir = tempDir("nolayer");
    writeExr(dir / "n.exr", gradient(2, 2), ExrPixelType::Float, {}, {{"depth", {"Z"}, std::vector<float>(4, 2.0f)}});
    try {
        readExrLayer(dir / "n.exr", "albedo");
        FAIL();
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("albedo"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("n.exr"), std::string::npos) << e.what();
    }
    // "dep" is a prefix of a layer's name, not a layer.
    EXPECT_THROW(readExrLayer(dir / "n.exr", "dep"), std::runtime_error);
    std::filesystem::remove_all(dir);
}

TEST(ExrImage, OutputPathCheckTakesTheExtension) {
    auto dir = tempDir("ext");
    EXPECT_EQ(checkOutputPath(dir / "p.png", ".png"), "");
    EXPECT_NE(checkOutputPath(dir / "p.exr", ".png").find("must end in .png"), std::string::npos);
    EXPECT_NE(checkOutputPath(dir / "nope" / "p.png", ".png").find("does not exist"), std::string::npos);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rt
