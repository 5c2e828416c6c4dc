// Line plots as SVG text, for precision-recall and ROC curves (Sect. 4.1) and any other (x, y)
// series: axes with ticks, labels, a legend. No dependencies; the result is a std::string.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/learn/evaluation.hpp"

namespace vigil::inline VIGIL_ABI {

/// One named line of (x, y) points; an empty colour picks one from a fixed palette.
struct plot_series {
    std::string name;
    std::vector<std::pair<double, double>> points;
    std::string colour;
};

/// Geometry of the plot: the data rectangle [x_min, x_max] x [y_min, y_max] is drawn into the
/// pixel rectangle from (margin_left, margin_top) to (width - margin_right, height - margin_bottom).
/// With the defaults a point (x, y) lands at
///   u = 70 + (x - x_min) / (x_max - x_min) * (width - 90),
///   v = 40 + (y_max - y) / (y_max - y_min) * (height - 100).
struct svg_plot_options {
    std::string title;
    std::string x_label;
    std::string y_label;
    double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
    int width = 640, height = 480;
    int margin_left = 70, margin_right = 20, margin_top = 40, margin_bottom = 60;
    int ticks = 5;  // intervals per axis
};

namespace detail {
inline std::string xml_escape(const std::string& s) {
    std::string out;
    for (const char c : s) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}
inline std::string number(double v, int precision = 2) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*f", precision, v);
    return buffer;
}
}  // namespace detail

/// The SVG document of the series. Points outside the data rectangle are clipped by the SVG
/// clip path, not moved. Throws vigil::error for an empty or inverted data rectangle, a plot
/// area without pixels, or a non-finite coordinate.
[[nodiscard]] inline std::string svg_line_plot(const std::vector<plot_series>& series, const svg_plot_options& o = {}) {
    if (!(o.x_max > o.x_min) || !(o.y_max > o.y_min))
        fail("svg_line_plot: the data rectangle [" + std::to_string(o.x_min) + ", " + std::to_string(o.x_max) +
             "] x [" + std::to_string(o.y_min) + ", " + std::to_string(o.y_max) + "] is empty");
    const int pw = o.width - o.margin_left - o.margin_right, ph = o.height - o.margin_top - o.margin_bottom;
    if (pw <= 0 || ph <= 0 || o.ticks < 1) fail("svg_line_plot: the plot area has no pixels");
    static constexpr std::array<const char*, 8> palette{"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                                        "#9467bd", "#8c564b", "#e377c2", "#17becf"};
    const auto u = [&](double x) { return o.margin_left + (x - o.x_min) / (o.x_max - o.x_min) * pw; };
    const auto v = [&](double y) { return o.margin_top + (o.y_max - y) / (o.y_max - o.y_min) * ph; };
    std::string s;
    s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(o.width) + "\" height=\"" +
         std::to_string(o.height) + "\" viewBox=\"0 0 " + std::to_string(o.width) + " " + std::to_string(o.height) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    s += "<defs><clipPath id=\"plot-area\"><rect x=\"" + std::to_string(o.margin_left) + "\" y=\"" +
         std::to_string(o.margin_top) + "\" width=\"" + std::to_string(pw) + "\" height=\"" + std::to_string(ph) +
         "\"/></clipPath></defs>\n";
    // Grid, ticks and tick labels.
    for (int k = 0; k <= o.ticks; ++k) {
        const double x = o.x_min + (o.x_max - o.x_min) * k / o.ticks, y = o.y_min + (o.y_max - o.y_min) * k / o.ticks;
        s += "<line x1=\"" + detail::number(u(x)) + "\" y1=\"" + std::to_string(o.margin_top) + "\" x2=\"" +
             detail::number(u(x)) + "\" y2=\"" + std::to_string(o.margin_top + ph) + "\" stroke=\"#dddddd\"/>\n";
        s += "<text x=\"" + detail::number(u(x)) + "\" y=\"" + std::to_string(o.margin_top + ph + 18) +
             "\" text-anchor=\"middle\">" + detail::number(x) + "</text>\n";
        s += "<line x1=\"" + std::to_string(o.margin_left) + "\" y1=\"" + detail::number(v(y)) + "\" x2=\"" +
             std::to_string(o.margin_left + pw) + "\" y2=\"" + detail::number(v(y)) + "\" stroke=\"#dddddd\"/>\n";
        s += "<text x=\"" + std::to_string(o.margin_left - 6) + "\" y=\"" + detail::number(v(y) + 4) +
             "\" text-anchor=\"end\">" + detail::number(y) + "</text>\n";
    }
    s += "<rect x=\"" + std::to_string(o.margin_left) + "\" y=\"" + std::to_string(o.margin_top) + "\" width=\"" +
         std::to_string(pw) + "\" height=\"" + std::to_string(ph) + "\" fill=\"none\" stroke=\"black\"/>\n";
    s += "<text x=\"" + std::to_string(o.width / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" +
         detail::xml_escape(o.title) + "</text>\n";
    s += "<text x=\"" + std::to_string(o.margin_left + pw / 2) + "\" y=\"" + std::to_string(o.height - 16) +
         "\" text-anchor=\"middle\">" + detail::xml_escape(o.x_label) + "</text>\n";
    s += "<text transform=\"translate(18 " + std::to_string(o.margin_top + ph / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + detail::xml_escape(o.y_label) + "</text>\n";
    // Series and legend.
    for (std::size_t i = 0; i < series.size(); ++i) {
        const plot_series& p = series[i];
        const std::string colour = p.colour.empty() ? palette[i % palette.size()] : p.colour;
        s += "<polyline clip-path=\"url(#plot-area)\" fill=\"none\" stroke=\"" + detail::xml_escape(colour) +
             "\" stroke-width=\"2\" points=\"";
        for (std::size_t k = 0; k < p.points.size(); ++k) {
            const auto [x, y] = p.points[k];
            if (!std::isfinite(x) || !std::isfinite(y))
                fail("svg_line_plot: series '" + p.name + "' point " + std::to_string(k) + " is not finite");
            // Appends, not "literal" + std::string: g++ 12 warns falsely (-Wrestrict) on that at -O3.
            if (k) s += ' ';
            s += detail::number(u(x));
            s += ',';
            s += detail::number(v(y));
        }
        s += "\"/>\n";
        const int ly = o.margin_top + 16 + 18 * static_cast<int>(i), lx = o.margin_left + pw - 170;
        s += "<line x1=\"" + std::to_string(lx) + "\" y1=\"" + std::to_string(ly - 4) + "\" x2=\"" +
             std::to_string(lx + 24) + "\" y2=\"" + std::to_string(ly - 4) + "\" stroke=\"" + detail::xml_escape(colour) +
             "\" stroke-width=\"2\"/>\n";
        s += "<text x=\"" + std::to_string(lx + 30) + "\" y=\"" + std::to_string(ly) + "\">" + detail::xml_escape(p.name) +
             "</text>\n";
    }
    s += "</svg>\n";
    return s;
}

/// A precision-recall curve as a series: x = recall, y = precision.
[[nodiscard]] inline plot_series precision_recall_series(const std::string& name, const std::vector<pr_point>& curve) {
    plot_series p{name, {}, {}};
    for (const pr_point& q : curve) p.points.emplace_back(q.recall(), q.precision());
    return p;
}
/// A ROC curve as a series: x = false-positive rate, y = true-positive rate.
[[nodiscard]] inline plot_series roc_series(const std::string& name, const std::vector<roc_point>& curve) {
    plot_series p{name, {}, {}};
    for (const roc_point& q : curve) p.points.emplace_back(q.false_positive_rate, q.true_positive_rate);
    return p;
}

}  // namespace vigil::inline VIGIL_ABI
