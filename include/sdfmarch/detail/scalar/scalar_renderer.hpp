#pragma once
// The scalar renderer: one ray at a time, written as plainly as the contract
// reads. It is the oracle the packet renderer is proven against, so its
// control flow (the marching loops and their exits) is deliberately its own.
#include <limits>

#include "sdfmarch/detail/shading/shading.hpp"
#include "sdfmarch/detail/shading/pixel_out.hpp"

SDFMARCH_KERNEL_BEGIN
namespace scalar {
using detail::FrameContext;
using detail::PixelAccum;

struct MarchResult {
    bool hit = false;
    float t = 0;
    float id = -1;
    unsigned steps = 0;
};

// Sphere tracing (docs/renderer.md section 4.1).
template <class Scene>
MarchResult march(const Scene& scene, const FrameContext& ctx, const Vec3<float>& ro, const Vec3<float>& rd, float t0) {
    MarchResult r;
    float t = t0;
    for (int i = 0; i < ctx.s.maxSteps; ++i) {
        Dist<float> h = sceneMap(scene, ro + rd * t);
        r.steps = unsigned(i + 1);
        if (h.d < ctx.s.surfEps * t) {
            r.hit = true;
            r.t = t;
            r.id = h.id;
            return r;
        }
        t += h.d;
        if (t > ctx.s.tmax) return r;
    }
    return r;
}

// Over-relaxed sphere tracing (Keinert et al. 2014): step omega*d while the
// unbounding spheres of consecutive samples overlap. On a sample whose sphere
// does not cover the step taken (or that lies inside an object), go back to the
// previous sample and take its plain step with omega = 1; each accepted step
// then lets omega grow back by relaxRecover, up to relaxOmega (relaxRecover = 0
// is Keinert's permanent fallback). Hits use the contract's test, only on
// samples that passed the overlap check, so they land where plain hits land.
template <class Scene>
MarchResult marchRelaxed(const Scene& scene, const FrameContext& ctx, const Vec3<float>& ro, const Vec3<float>& rd,
                         float t0) {
    MarchResult r;
    float t = t0, prevD = 0.0f, stepLen = 0.0f, omega = ctx.s.relaxOmega;
    for (int i = 0; i < ctx.s.maxSteps; ++i) {
        Dist<float> h = sceneMap(scene, ro + rd * t);
        r.steps = unsigned(i + 1);
        if (omega > 1.0f && (h.d < 0.0f || h.d + prevD < stepLen)) {
            t = t - stepLen + prevD;
            stepLen = prevD;
            omega = 1.0f;
            continue;
        }
        if (h.d < ctx.s.surfEps * t) {
            r.hit = true;
            r.t = t;
            r.id = h.id;
            return r;
        }
        float step = omega * h.d;
        if (omega > 1.0f && t + step > ctx.s.tmax) step = h.d;  // never let relaxation alone end the ray
        omega = min(omega + ctx.s.relaxRecover, ctx.s.relaxOmega);
        t += step;
        stepLen = step;
        prevD = h.d;
        if (t > ctx.s.tmax) return r;
    }
    return r;
}

// Hard shadow (docs/renderer.md section 6): 0 when something blocks the light, else 1.
template <class Scene>
float calcHardShadow(const Scene& scene, const FrameContext& ctx, const Vec3<float>& o, const Vec3<float>& lig,
                     unsigned& samples) {
    float t = ctx.s.shadowMint;
    for (int i = 0; i < ctx.s.shadowSteps; ++i) {
        float h = fieldDistance(scene, o + lig * t);
        ++samples;
        if (h < ctx.s.shadowHitEps) return 0.0f;
        t += h;
        if (t > ctx.s.shadowTmax) return 1.0f;
    }
    return 1.0f;
}

// Soft shadow (docs/renderer.md section 6): the worst clearance-over-distance k*h/t along the way.
template <class Scene>
float calcSoftShadow(const Scene& scene, const FrameContext& ctx, const Vec3<float>& o, const Vec3<float>& lig,
                     unsigned& samples) {
    float res = 1.0f;
    float t = ctx.s.shadowMint;
    for (int i = 0; i < ctx.s.shadowSteps; ++i) {
        float h = fieldDistance(scene, o + lig * t);
        ++samples;
        res = min(res, ctx.s.shadowK * h / t);
        if (res < ctx.s.softStop) break;
        t += clamp(h, ctx.s.softStepMin, ctx.s.softStepMax);
        if (t > ctx.s.shadowTmax) break;
    }
    float s = clamp01(res);
    return s * s * (3.0f - 2.0f * s);
}

// One camera sample of pixel (px, py) at sub-pixel offset (ox, oy).
template <class Scene>
SampleRecord renderSample(const Scene& scene, const FrameContext& ctx, int px, int py, float ox, float oy) {
    SampleRecord rec;
    const RenderSettings& s = ctx.s;
    float u, v;
    screenUV(float(px), float(py), ox, oy, s.width, s.height, u, v);
    Vec3<float> ro(ctx.cam.ro);
    Vec3<float> rd = camRay(ctx.cam, u, v);
    float t0 = s.tmin;
    if (s.dither > 0) t0 += s.dither * ign(float(px), float(py));

    MarchResult m = s.march == MarchMode::Relaxed ? marchRelaxed(scene, ctx, ro, rd, t0) : march(scene, ctx, ro, rd, t0);
    rec.steps = m.steps;
    rec.samples[StagePrimary] = m.steps;

    Vec3<float> col;
    if (!m.hit) {
        rec.t = std::numeric_limits<float>::infinity();
        rec.id = -1;
        if (s.view == View::Beauty) col = shadeMiss(ctx, rd);
        else if (s.view == View::Steps) col = stepsRamp(ctx, float(m.steps));
        if (s.view == View::Beauty) col = applyGamma(ctx, col);
    } else {
        rec.t = m.t;
        rec.id = materialIdInt(m.id);
        Vec3<float> p = ro + rd * m.t;
        Vec3<float> n;
        if (ctx.needNormal) {
            n = surfaceNormal(scene, ctx, p);
            rec.samples[StageNormal] = unsigned(normalSamples(ctx));
        }
        Vec3<float> alb = s.stages.materials ? sceneAlbedo(scene, p, m.id)
                                             : (s.stages.lit() ? Vec3<float>(s.unlitAlbedo) : Vec3<float>(1, 1, 1));
        float sha = 1.0f, ao = 1.0f;
        if (ctx.needShadow) {
            Vec3<float> o = p + n * s.shadowOffset;
            Vec3<float> lig(ctx.lig);
            sha = s.stages.shadows == ShadowMode::Hard ? calcHardShadow(scene, ctx, o, lig, rec.samples[StageShadow])
                                                       : calcSoftShadow(scene, ctx, o, lig, rec.samples[StageShadow]);
        }
        if (ctx.needAO) {
            ao = calcAO(scene, ctx, p, n);
            rec.samples[StageAO] = unsigned(s.aoSamples);
        }
        switch (s.view) {
            case View::Beauty:
                col = applyGamma(ctx, applyFog(ctx, shadeHit(ctx, n, rd, alb, sha, ao), m.t));
                break;
            case View::Normals: col = Vec3<float>(0.5f, 0.5f, 0.5f) + n * 0.5f; break;
            case View::Steps: col = stepsRamp(ctx, float(m.steps)); break;
            case View::Depth: { float g = m.t / s.tmax; col = Vec3<float>(g, g, g); } break;
        }
        rec.normal[0] = n.x; rec.normal[1] = n.y; rec.normal[2] = n.z;
        rec.albedo[0] = alb.x; rec.albedo[1] = alb.y; rec.albedo[2] = alb.z;
        rec.shadow = sha;
        rec.ao = ao;
    }
    rec.color[0] = col.x; rec.color[1] = col.y; rec.color[2] = col.z;
    return rec;
}

// Renders one tile, pixel by pixel, sample by sample.
template <class Scene>
void renderTile(const Scene& scene, const FrameContext& ctx, const Tile& tile, const RenderTarget& target,
                RenderStats& stats) {
    const int n = ctx.s.aa;
    for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
            PixelAccum acc;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    SampleRecord r = renderSample(scene, ctx, x, y, (float(i) + 0.5f) / float(n), (float(j) + 0.5f) / float(n));
                    accumulate(acc, r);
                    storeSampleRecord(ctx, target, x, y, j * n + i, r);
                }
            finishPixel(ctx, target, x, y, acc);
            countPixel(stats, acc);
            for (int k = 0; k < StageCount; ++k) stats.stage[k].laneSlots += acc.samples[k];  // one lane
        }
}

}  // namespace scalar
SDFMARCH_KERNEL_END
