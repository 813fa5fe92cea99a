#version 460
// Wavefront "resolve": the film's sums become the image, one invocation per pixel. Beauty = radiance sum /
// samples kept (alpha 1: the film is opaque); albedo = its mean over the samples; normal = the mean's
// direction (0 where no sample hit); depth = the nearest first hit's camera-space depth (+inf: none).
// Contract: writes resolved[pixel] (RGBA), and with AOVs resolvedAlbedo[pixel] (rgb, w 0) and
// resolvedNormalDepth[pixel] (xyz, w depth); pc.pathCount carries the total samples per pixel.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/pt.h"
#include "lib/common.glsl"
#include "lib/pt_scene.glsl"

layout(push_constant, scalar) uniform Push { PtResolvePush pc; };
#include "lib/pt_path.glsl"

void main() {
    uint pixel = linearInvocationIndex();
    if (pixel >= frame.pixelCount) return;
    vec4 film = ptLoadVec4(frame.film, pixel);
    vec3 beauty = film.w > 0.0 ? film.rgb / film.w : vec3(0.0);
    ptStoreVec4(pc.resolved, pixel, vec4(beauty, 1.0));
    if (ptHas(kPtFeatureAovs)) {
        float samples = float(frame.samplesPerPixel);
        ptStoreVec4(pc.resolvedAlbedo, pixel, vec4(ptLoadVec4(frame.filmAlbedo, pixel).rgb / samples, 0.0));
        vec4 nd = ptLoadVec4(frame.filmNormalDepth, pixel);
        float len = length(nd.xyz);
        float depth = nd.w == 0.0 ? kPtInf : nd.w;  // 0: no sample hit (pt_accumulate)
        ptStoreVec4(pc.resolvedNormalDepth, pixel, vec4(len > 0.0 ? nd.xyz / len : vec3(0.0), depth));
    }
}
