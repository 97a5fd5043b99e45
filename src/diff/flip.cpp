// LDR-FLIP (Andersson, Nilsson, Akenine-Moller, Oskarsson, Astrom, Fairchild: "FLIP: A
// Difference Evaluator for Alternating Images", Proc. ACM Comput. Graph. Interact. Tech.
// 3(2), 2020), written from the paper: a colour pipeline (YyCxCz, CSF filtering, Hunt-
// adjusted L*a*b*, HyAB distance, error redistribution) and a feature pipeline (edge and
// point detectors on the achromatic channel), combined per pixel.
// Scope and simplifications: LDR-FLIP only (no HDR-FLIP exposure bracketing); filters
// truncated at 3 standard deviations and applied separably with edge clamping; single
// precision; no pooling beyond the per-pixel map (callers take the mean).
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/srgb.h"
#include "glint/image_diff.h"

namespace glint {
namespace {

constexpr float kPiF = 3.14159265358979f;

// Paper constants: colour-difference exponent qc, redistribution knee (pc, pt), feature
// filter width w in degrees, feature exponent qf.
constexpr float kQc = 0.7f;
constexpr float kPc = 0.4f;
constexpr float kPt = 0.95f;
constexpr float kW = 0.082f;
constexpr float kQf = 0.5f;

// CSF filter constants per opponent channel (paper, Section 4.1 table): achromatic,
// red-green, blue-yellow; each filter is a1*sqrt(pi/b1)*exp(-pi^2 x^2/b1) + the same
// with (a2, b2), x in degrees.
struct CsfParams {
    float a1, b1, a2, b2;
};
constexpr CsfParams kCsf[3] = {{1.0f, 0.0047f, 0.0f, 1e-5f},
                               {1.0f, 0.0053f, 0.0f, 1e-5f},
                               {34.1f, 0.04f, 13.5f, 0.025f}};

// D65 reference white: XYZ of linear sRGB (1, 1, 1).
constexpr float kWhite[3] = {0.950428545f, 1.0f, 1.088900371f};

using Plane = std::vector<float>;

struct Planes3 {
    Plane c[3];
};

void linear_rgb_to_xyz(const float rgb[3], float xyz[3]) {
    // IEC 61966-2-1 primaries, D65.
    xyz[0] = 0.4124564f * rgb[0] + 0.3575761f * rgb[1] + 0.1804375f * rgb[2];
    xyz[1] = 0.2126729f * rgb[0] + 0.7151522f * rgb[1] + 0.0721750f * rgb[2];
    xyz[2] = 0.0193339f * rgb[0] + 0.1191920f * rgb[1] + 0.9503041f * rgb[2];
}

void xyz_to_linear_rgb(const float xyz[3], float rgb[3]) {
    rgb[0] = 3.2404542f * xyz[0] - 1.5371385f * xyz[1] - 0.4985314f * xyz[2];
    rgb[1] = -0.9692660f * xyz[0] + 1.8760108f * xyz[1] + 0.0415560f * xyz[2];
    rgb[2] = 0.0556434f * xyz[0] - 0.2040259f * xyz[1] + 1.0572252f * xyz[2];
}

// YyCxCz (Kolpatzik and Bouman 1992): CIELAB with the cube root dropped, so it is
// linear in XYZ and can be filtered.
void xyz_to_ycxcz(const float xyz[3], float out[3]) {
    const float x = xyz[0] / kWhite[0], y = xyz[1] / kWhite[1], z = xyz[2] / kWhite[2];
    out[0] = 116.0f * y - 16.0f;
    out[1] = 500.0f * (x - y);
    out[2] = 200.0f * (y - z);
}

void ycxcz_to_xyz(const float in[3], float xyz[3]) {
    const float y = (in[0] + 16.0f) / 116.0f;
    xyz[1] = y * kWhite[1];
    xyz[0] = (in[1] / 500.0f + y) * kWhite[0];
    xyz[2] = (y - in[2] / 200.0f) * kWhite[2];
}

float lab_f(float t) {
    // CIE 1976: cube root above (6/29)^3, linear segment below.
    const float delta = 6.0f / 29.0f;
    return t > delta * delta * delta ? std::cbrt(t) : t / (3.0f * delta * delta) + 4.0f / 29.0f;
}

// Linear RGB -> CIELAB -> Hunt-adjusted (a, b scaled by 0.01 L: chroma appears
// stronger at higher luminance, paper Section 4.1).
void linear_rgb_to_hunt_lab(const float rgb[3], float out[3]) {
    float xyz[3];
    linear_rgb_to_xyz(rgb, xyz);
    const float fx = lab_f(xyz[0] / kWhite[0]);
    const float fy = lab_f(xyz[1] / kWhite[1]);
    const float fz = lab_f(xyz[2] / kWhite[2]);
    const float l = 116.0f * fy - 16.0f;
    out[0] = l;
    out[1] = 0.01f * l * 500.0f * (fx - fy);
    out[2] = 0.01f * l * 200.0f * (fy - fz);
}

// HyAB distance (Abasi et al. 2020): city-block in L, Euclidean in (a, b).
float hyab(const float p[3], const float q[3]) {
    const float da = p[1] - q[1], db = p[2] - q[2];
    return std::abs(p[0] - q[0]) + std::sqrt(da * da + db * db);
}

// Separable convolution with edge clamping: rows with `kx`, then columns with `ky`.
Plane convolve(const Plane& in, int w, int h, const std::vector<float>& kx,
               const std::vector<float>& ky) {
    const int rx = static_cast<int>(kx.size() / 2);
    const int ry = static_cast<int>(ky.size() / 2);
    Plane tmp(in.size()), out(in.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float sum = 0.0f;
            for (int i = -rx; i <= rx; ++i) {
                const int sx = std::min(std::max(x + i, 0), w - 1);
                sum += kx[size_t(i + rx)] * in[size_t(y) * size_t(w) + size_t(sx)];
            }
            tmp[size_t(y) * size_t(w) + size_t(x)] = sum;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float sum = 0.0f;
            for (int i = -ry; i <= ry; ++i) {
                const int sy = std::min(std::max(y + i, 0), h - 1);
                sum += ky[size_t(i + ry)] * tmp[size_t(sy) * size_t(w) + size_t(x)];
            }
            out[size_t(y) * size_t(w) + size_t(x)] = sum;
        }
    return out;
}

// CSF-filters the three YyCxCz planes. Each 2D kernel sum_i c_i g_i(x) g_i(y) is a sum
// of separable Gaussians, normalised so its weights sum to 1 over the kernel footprint.
Planes3 csf_filter(const Planes3& ycxcz, int w, int h, float ppd) {
    // Radius: 3 standard deviations of the widest Gaussian (b = 0.04, sigma =
    // sqrt(b / (2 pi^2)) degrees), as the paper sizes its filters.
    const float max_b = 0.04f;
    const int radius =
        static_cast<int>(std::ceil(3.0f * std::sqrt(max_b / (2.0f * kPiF * kPiF)) * ppd));
    const float dx = 1.0f / ppd;  // degrees per pixel
    Planes3 out;
    for (int ch = 0; ch < 3; ++ch) {
        const CsfParams& p = kCsf[ch];
        const float a[2] = {p.a1, p.a2};
        const float b[2] = {p.b1, p.b2};
        std::vector<float> g[2];
        double c[2] = {0.0, 0.0};
        double total = 0.0;
        for (int t = 0; t < 2; ++t) {
            g[t].resize(size_t(2 * radius + 1));
            double sum1d = 0.0;
            for (int i = -radius; i <= radius; ++i) {
                const float x = float(i) * dx;
                g[t][size_t(i + radius)] = std::exp(-kPiF * kPiF * x * x / b[t]);
                sum1d += g[t][size_t(i + radius)];
            }
            c[t] = double(a[t]) * std::sqrt(double(kPiF) / double(b[t]));
            total += c[t] * sum1d * sum1d;
        }
        out.c[ch].assign(ycxcz.c[ch].size(), 0.0f);
        for (int t = 0; t < 2; ++t) {
            if (a[t] == 0.0f) continue;
            const Plane filtered = convolve(ycxcz.c[ch], w, h, g[t], g[t]);
            const float scale = static_cast<float>(c[t] / total);
            for (size_t i = 0; i < filtered.size(); ++i) out.c[ch][i] += scale * filtered[i];
        }
    }
    return out;
}

struct FeatureKernels {
    std::vector<float> gauss;  // normalised to sum 1
    std::vector<float> edge;   // first derivative: positive part sums to 1, negative to -1
    std::vector<float> point;  // second derivative: likewise
};

FeatureKernels make_feature_kernels(float ppd) {
    // Paper Section 4.2: sigma = 0.5 * w * ppd pixels, radius = ceil(3 sigma).
    const float sigma = 0.5f * kW * ppd;
    const int radius = static_cast<int>(std::ceil(3.0f * sigma));
    FeatureKernels k;
    const size_t n = size_t(2 * radius + 1);
    k.gauss.resize(n);
    k.edge.resize(n);
    k.point.resize(n);
    double gsum = 0.0, epos = 0.0, eneg = 0.0, ppos = 0.0, pneg = 0.0;
    for (int i = -radius; i <= radius; ++i) {
        const float x = float(i);
        const float g = std::exp(-x * x / (2.0f * sigma * sigma));
        const float e = -x * g;
        const float p = (x * x / (sigma * sigma) - 1.0f) * g;
        k.gauss[size_t(i + radius)] = g;
        k.edge[size_t(i + radius)] = e;
        k.point[size_t(i + radius)] = p;
        gsum += g;
        (e > 0 ? epos : eneg) += e;
        (p > 0 ? ppos : pneg) += p;
    }
    // The 2D kernels are (1D derivative) x (Gaussian); normalising each factor this way
    // normalises the positive and negative lobes of the 2D kernel the same way.
    for (size_t i = 0; i < n; ++i) {
        k.gauss[i] = static_cast<float>(k.gauss[i] / gsum);
        k.edge[i] = static_cast<float>(k.edge[i] / (k.edge[i] > 0 ? epos : -eneg));
        k.point[i] = static_cast<float>(k.point[i] / (k.point[i] > 0 ? ppos : -pneg));
    }
    return k;
}

struct Features {
    Plane edge;   // gradient magnitude of the edge detector
    Plane point;  // magnitude of the point detector
};

Features detect_features(const Plane& achromatic, int w, int h, const FeatureKernels& k) {
    const Plane ex = convolve(achromatic, w, h, k.edge, k.gauss);
    const Plane ey = convolve(achromatic, w, h, k.gauss, k.edge);
    const Plane px = convolve(achromatic, w, h, k.point, k.gauss);
    const Plane py = convolve(achromatic, w, h, k.gauss, k.point);
    Features f;
    f.edge.resize(achromatic.size());
    f.point.resize(achromatic.size());
    for (size_t i = 0; i < achromatic.size(); ++i) {
        f.edge[i] = std::sqrt(ex[i] * ex[i] + ey[i] * ey[i]);
        f.point[i] = std::sqrt(px[i] * px[i] + py[i] * py[i]);
    }
    return f;
}

// YyCxCz planes and the normalised achromatic plane (Y / Yn in [0, 1]) of an image.
void prepare(const FloatImage& image, const int ch[3], bool linear, Planes3& ycxcz,
             Plane& achromatic) {
    const size_t n = size_t(image.width) * size_t(image.height);
    for (auto& plane : ycxcz.c) plane.resize(n);
    achromatic.resize(n);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const size_t i = size_t(y) * size_t(image.width) + size_t(x);
            float rgb[3];
            for (int c = 0; c < 3; ++c) {
                float v = image.at(x, y, ch[c]);
                if (!std::isfinite(v)) v = 0.0f;
                v = std::min(std::max(v, 0.0f), 1.0f);
                rgb[c] = linear ? v : srgb_decode(v);
            }
            float xyz[3], opp[3];
            linear_rgb_to_xyz(rgb, xyz);
            xyz_to_ycxcz(xyz, opp);
            for (int c = 0; c < 3; ++c) ycxcz.c[c][i] = opp[c];
            achromatic[i] = (opp[0] + 16.0f) / 116.0f;
        }
}

}  // namespace

Result<FloatImage> compute_flip(const FloatImage& reference, const FloatImage& test,
                                const FlipOptions& options) {
    if (reference.width != test.width || reference.height != test.height)
        return Error{"FLIP: image sizes differ: " + std::to_string(reference.width) + "x" +
                     std::to_string(reference.height) + " vs " + std::to_string(test.width) +
                     "x" + std::to_string(test.height)};
    const int rc[3] = {reference.find_channel("R"), reference.find_channel("G"),
                       reference.find_channel("B")};
    const int tc[3] = {test.find_channel("R"), test.find_channel("G"), test.find_channel("B")};
    if (reference.empty() || rc[0] < 0 || rc[1] < 0 || rc[2] < 0 || tc[0] < 0 || tc[1] < 0 ||
        tc[2] < 0)
        return Error{"FLIP: both images need R, G, B channels"};
    if (!(options.pixels_per_degree > 0.0f))
        return Error{"FLIP: pixels per degree must be > 0"};
    const int w = reference.width, h = reference.height;
    const float ppd = options.pixels_per_degree;

    Planes3 ref_opp, test_opp;
    Plane ref_y, test_y;
    prepare(reference, rc, options.inputs_linear, ref_opp, ref_y);
    prepare(test, tc, options.inputs_linear, test_opp, test_y);

    // Colour pipeline: CSF filtering in YyCxCz, back to linear RGB clamped to the
    // display gamut, then Hunt-adjusted L*a*b*.
    const Planes3 ref_f = csf_filter(ref_opp, w, h, ppd);
    const Planes3 test_f = csf_filter(test_opp, w, h, ppd);

    // Largest colour error in the space, between green and blue (paper: cmax).
    const float green[3] = {0.0f, 1.0f, 0.0f}, blue[3] = {0.0f, 0.0f, 1.0f};
    float green_lab[3], blue_lab[3];
    linear_rgb_to_hunt_lab(green, green_lab);
    linear_rgb_to_hunt_lab(blue, blue_lab);
    const float cmax = std::pow(hyab(green_lab, blue_lab), kQc);
    const float pccmax = kPc * cmax;

    // Feature pipeline on the unfiltered achromatic channel.
    const FeatureKernels kernels = make_feature_kernels(ppd);
    const Features ref_feat = detect_features(ref_y, w, h, kernels);
    const Features test_feat = detect_features(test_y, w, h, kernels);

    FloatImage out(w, h, {"flip"});
    const float inv_sqrt2 = 1.0f / std::sqrt(2.0f);
    for (size_t i = 0; i < size_t(w) * size_t(h); ++i) {
        float lab[2][3];
        const Planes3* planes[2] = {&ref_f, &test_f};
        for (int k = 0; k < 2; ++k) {
            const float opp[3] = {planes[k]->c[0][i], planes[k]->c[1][i], planes[k]->c[2][i]};
            float xyz[3], rgb[3];
            ycxcz_to_xyz(opp, xyz);
            xyz_to_linear_rgb(xyz, rgb);
            for (float& v : rgb) v = std::min(std::max(v, 0.0f), 1.0f);
            linear_rgb_to_hunt_lab(rgb, lab[k]);
        }
        // Redistribute the colour error onto [0, 1]: the lower pc of the range maps
        // onto [0, pt], the rest onto [pt, 1].
        const float dc = std::pow(hyab(lab[0], lab[1]), kQc);
        float color_error = dc < pccmax ? (kPt / pccmax) * dc
                                        : kPt + (dc - pccmax) / (cmax - pccmax) * (1.0f - kPt);
        color_error = std::min(std::max(color_error, 0.0f), 1.0f);

        const float edge_diff = std::abs(ref_feat.edge[i] - test_feat.edge[i]);
        const float point_diff = std::abs(ref_feat.point[i] - test_feat.point[i]);
        const float feature_error =
            std::pow(std::min(inv_sqrt2 * std::max(edge_diff, point_diff), 1.0f), kQf);
        out.data[i] = std::pow(color_error, 1.0f - feature_error);
    }
    return out;
}

}  // namespace glint
