// rendertool-compare: error metrics between EXR images, for scripts (tools/) and people.
//   rendertool-compare RESULT.exr REFERENCE.exr [--json]   RMSE, relative MSE, max |diff|, means
//   rendertool-compare --mean IMAGE.exr [--json]           the mean R, G, B
// Exit status 0, or 1 with one sentence on stderr (unreadable file, different sizes).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "engine/io/exr_image.h"
#include "engine/io/image_compare.h"

int main(int argc, char** argv) {
    std::vector<std::string> files;
    bool json = false, mean = false;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--json") == 0) json = true;
        else if (std::strcmp(argv[i], "--mean") == 0) mean = true;
        else files.emplace_back(argv[i]);
    }
    if (files.size() != (mean ? 1u : 2u)) {
        std::fprintf(stderr, "usage: rendertool-compare RESULT.exr REFERENCE.exr [--json]\n"
                             "       rendertool-compare --mean IMAGE.exr [--json]\n");
        return 2;
    }
    try {
        if (mean) {
            double rgb[3];
            rt::imageMean(rt::readExr(files[0]), rgb);
            if (json)
                std::printf("{\"mean\": [%.9g, %.9g, %.9g]}\n", rgb[0], rgb[1], rgb[2]);
            else
                std::printf("mean %.6g %.6g %.6g\n", rgb[0], rgb[1], rgb[2]);
            return 0;
        }
        rt::ImageDifference d = rt::compareImages(rt::readExr(files[0]), rt::readExr(files[1]));
        if (json)
            std::printf("{\"rmse\": %.9g, \"relative_mse\": %.9g, \"max_abs\": %.9g, \"mean_result\": %.9g, "
                        "\"mean_reference\": %.9g, \"non_finite\": %llu}\n",
                        d.rmse, d.relativeMse, d.maxAbs, d.meanA, d.meanB, static_cast<unsigned long long>(d.nonFinite));
        else
            std::printf("rmse %.6g  relative mse %.6g  max |diff| %.6g  mean %.6g vs %.6g\n", d.rmse, d.relativeMse,
                        d.maxAbs, d.meanA, d.meanB);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rendertool-compare: error: %s\n", e.what());
        return 1;
    }
}
