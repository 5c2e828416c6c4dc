// Loading OpenCV cascade XML: the `opencv-cascade-classifier` format (HAAR and LBP features,
// stageType BOOST) and the old haartraining format (<size>, <stages>/<trees>, e.g. vehicle
// cascades in the wild). Values are converted exactly as cv::CascadeClassifier converts them
// (float thresholds and leaves, stage thresholds minus 1e-5f), so detections match OpenCV's.
// Every malformed input gives a vigil::error naming the file, the line and the element: returned
// by the try_ forms, thrown (or passed to the failure handler) by the others.
// load_cascade also reads the vigil cascade format (vigil/haar/binary.hpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/file.hpp"
#include "vigil/haar/binary.hpp"
#include "vigil/haar/cascade.hpp"
#include "vigil/haar/detail/xml.hpp"

namespace vigil::inline VIGIL_ABI {

namespace detail::cascade_xml {

using xml::element;

/// Reads a cascade from the XML tree. Every check returns the error "<source>:<line>: <element>:
/// what" as a result, so that the reader works without exceptions.
class reader {
public:
    explicit reader(std::string source) : source_(std::move(source)) {}

    [[nodiscard]] error bad(const element& e, const std::string& what) const {
        return error(source_ + ":" + std::to_string(e.line) + ": <" + e.name + ">: " + what);
    }
    result<const element*> child(const element& e, std::string_view name) const {
        if (const element* c = e.find(name)) return c;
        return bad(e, "missing <" + std::string(name) + ">");
    }
    result<std::vector<std::string_view>> numbers(const element& e) const {
        if (!e.children.empty()) return bad(e, "expected numbers, found the element <" + e.children.front().name + ">");
        return xml::tokens(e.text);
    }
    result<double> real(const element& e, std::string_view token) const {
        double v = 0;
        if (!xml::to_double(token, v)) return bad(e, "'" + std::string(token) + "' is not a number");
        if (!std::isfinite(v)) return bad(e, "'" + std::string(token) + "' is not finite");
        return v;
    }
    result<int> integer(const element& e, std::string_view token) const {
        long long v = 0;
        if (!xml::to_int(token, v)) return bad(e, "'" + std::string(token) + "' is not an integer");
        if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
            return bad(e, "'" + std::string(token) + "' does not fit in 32 bits");
        return static_cast<int>(v);
    }
    /// The only token of `e`; `what` names it in the message ("number", "integer", "word").
    result<std::string_view> one_token(const element& e, const char* what) const {
        auto t = numbers(e);
        if (!t) return t.error();
        if (t->size() != 1) return bad(e, std::string("expected one ") + what + ", found " + std::to_string(t->size()));
        return t->front();
    }
    result<double> one_real(const element& e) const {
        auto t = one_token(e, "number");
        if (!t) return t.error();
        return real(e, *t);
    }
    result<int> one_int(const element& e) const {
        auto t = one_token(e, "integer");
        if (!t) return t.error();
        return integer(e, *t);
    }
    result<int> child_int(const element& e, std::string_view name) const {
        auto c = child(e, name);
        if (!c) return c.error();
        return one_int(**c);
    }
    result<std::string> word(const element& e) const {
        auto t = one_token(e, "word");
        if (!t) return t.error();
        return std::string(*t);
    }
    /// The <_> items of the sequence element `name` inside `e`.
    result<std::vector<const element*>> items(const element& e, std::string_view name) const {
        auto seq = child(e, name);
        if (!seq) return seq.error();
        return items(**seq);
    }
    result<std::vector<const element*>> items(const element& seq) const {
        std::vector<const element*> out;
        for (const auto& c : seq.children) {
            if (c.name != "_") return bad(c, "expected a sequence item <_> inside <" + seq.name + ">");
            out.push_back(&c);
        }
        return out;
    }
    // A rectangle "x y w h [weight]" given as the text of `e`.
    result<weighted_rect> rect_of(const element& e, bool weighted) const {
        auto t = numbers(e);
        if (!t) return t.error();
        if (t->size() != (weighted ? 5u : 4u))
            return bad(e, std::string("expected \"x y width height") + (weighted ? " weight\"" : "\"") + ", found " +
                              std::to_string(t->size()) + " numbers");
        int v[4]{};
        for (std::size_t i = 0; i < 4; ++i) {
            auto n = integer(e, (*t)[i]);
            if (!n) return n.error();
            v[i] = *n;
        }
        weighted_rect r;
        r.box = {v[0], v[1], v[2], v[3]};
        if (weighted) {
            auto w = real(e, (*t)[4]);
            if (!w) return w.error();
            r.weight = static_cast<float>(*w);
        }
        return r;
    }
    result<haar_feature> haar_of(const element& f) const {
        haar_feature out;
        auto rects = child(f, "rects");
        if (!rects) return rects.error();
        auto list = items(**rects);
        if (!list) return list.error();
        if (list->size() < 2 || list->size() > 3)
            return bad(**rects, "expected 2 or 3 rectangles, found " + std::to_string(list->size()));
        for (const element* r : *list) {
            auto wr = rect_of(*r, true);
            if (!wr) return wr.error();
            out.rects[static_cast<std::size_t>(out.count++)] = *wr;
        }
        if (const element* t = f.find("tilted")) {
            auto tilted = one_int(*t);
            if (!tilted) return tilted.error();
            out.tilted = *tilted != 0;
        }
        return out;
    }

    // ---- the opencv-cascade-classifier format (cv::CascadeClassifierImpl::Data::read) ----
    result<cascade> read_new(const element& root) const {
        cascade c;
        auto stage_type = child(root, "stageType");
        if (!stage_type) return stage_type.error();
        auto stage_word = word(**stage_type);
        if (!stage_word) return stage_word.error();
        if (*stage_word != "BOOST") return bad(**stage_type, "only BOOST cascades are supported, got " + *stage_word);
        auto feature_type = child(root, "featureType");
        if (!feature_type) return feature_type.error();
        auto kind = word(**feature_type);
        if (!kind) return kind.error();
        if (*kind == "HAAR") c.kind = feature_kind::haar;
        else if (*kind == "LBP") c.kind = feature_kind::lbp;
        else return bad(**feature_type, "feature type " + *kind + " is not supported (expected HAAR or LBP)");
        auto width = child_int(root, "width");
        if (!width) return width.error();
        auto height = child_int(root, "height");
        if (!height) return height.error();
        c.window = {*width, *height};
        if (c.window.width <= 0 || c.window.height <= 0) return bad(root, "window size must be positive");
        auto params = child(root, "featureParams");
        if (!params) return params.error();
        auto categories = child_int(**params, "maxCatCount");
        if (!categories) return categories.error();
        c.categories = *categories;
        if (c.categories < 0 || c.categories > 4096) return bad(**params, "maxCatCount out of range");

        auto stages = items(root, "stages");
        if (!stages) return stages.error();
        for (const element* st : *stages)
            if (auto r = read_new_stage(*st, c); !r) return r.error();
        auto features = items(root, "features");
        if (!features) return features.error();
        for (const element* f : *features) {
            if (c.kind == feature_kind::haar) {
                auto h = haar_of(*f);
                if (!h) return h.error();
                c.haar_features.push_back(*h);
            } else {
                auto block = child(*f, "rect");
                if (!block) return block.error();
                auto r = rect_of(**block, false);
                if (!r) return r.error();
                c.lbp_features.push_back({r->box});
            }
        }
        return c;
    }

    // One <_> of <stages> in the new format, appended to `c`.
    result<void> read_new_stage(const element& st, cascade& c) const {
        cascade_stage stage;
        const element* thr = st.find("stageThreshold");
        if (!thr) return bad(st, "stage " + std::to_string(c.stages.size()) + ": missing <stageThreshold>");
        auto threshold = one_real(*thr);
        if (!threshold) return threshold.error();
        stage.threshold = static_cast<float>(*threshold) - stage_threshold_epsilon;
        stage.first_tree = static_cast<int>(c.trees.size());
        auto weak = child(st, "weakClassifiers");
        if (!weak) return weak.error();
        auto trees = items(**weak);
        if (!trees) return trees.error();
        for (const element* w : *trees)
            if (auto r = read_new_tree(*w, c); !r) return r.error();
        stage.tree_count = static_cast<int>(c.trees.size()) - stage.first_tree;
        if (stage.tree_count == 0) return bad(**weak, "stage " + std::to_string(c.stages.size()) + " has no weak classifiers");
        c.stages.push_back(stage);
        return {};
    }

    // One weak classifier of the new format: <internalNodes> (left right feature threshold, or
    // left right feature and the subset words for LBP) and <leafValues>, appended to `c`.
    result<void> read_new_tree(const element& w, cascade& c) const {
        const int words = c.subset_words();
        const std::size_t node_step = 3 + static_cast<std::size_t>(c.categories > 0 ? words : 1);
        auto internal = child(w, "internalNodes");
        if (!internal) return internal.error();
        auto leaf_values = child(w, "leafValues");
        if (!leaf_values) return leaf_values.error();
        auto nt = numbers(**internal);
        if (!nt) return nt.error();
        auto lt = numbers(**leaf_values);
        if (!lt) return lt.error();
        if (nt->empty() || nt->size() % node_step != 0)
            return bad(**internal, "expected a multiple of " + std::to_string(node_step) + " numbers, found " +
                                       std::to_string(nt->size()));
        weak_tree tree;
        tree.first_node = static_cast<int>(c.nodes.size());
        tree.node_count = static_cast<int>(nt->size() / node_step);
        tree.first_leaf = static_cast<int>(c.leaves.size());
        if (lt->size() != static_cast<std::size_t>(tree.node_count) + 1)
            return bad(**leaf_values, "expected " + std::to_string(tree.node_count + 1) + " leaf values, found " +
                                          std::to_string(lt->size()));
        for (std::size_t i = 0; i < nt->size(); i += node_step) {
            int head[3]{};  // left, right, feature
            for (std::size_t k = 0; k < 3; ++k) {
                auto v = integer(**internal, (*nt)[i + k]);
                if (!v) return v.error();
                head[k] = *v;
            }
            tree_node node;
            node.left = head[0];
            node.right = head[1];
            node.feature = head[2];
            if (c.categories > 0) {
                for (int k = 0; k < words; ++k) {
                    auto v = integer(**internal, (*nt)[i + 3 + static_cast<std::size_t>(k)]);
                    if (!v) return v.error();
                    c.subsets.push_back(*v);
                }
            } else {
                auto v = real(**internal, (*nt)[i + 3]);
                if (!v) return v.error();
                node.threshold = static_cast<float>(*v);
            }
            c.nodes.push_back(node);
        }
        for (const auto t : *lt) {
            auto v = real(**leaf_values, t);
            if (!v) return v.error();
            c.leaves.push_back(static_cast<float>(*v));
        }
        c.trees.push_back(tree);
        return {};
    }

    // ---- the old haartraining format, converted as cv::CascadeClassifier does in memory ----
    result<cascade> read_old(const element& root) const {
        cascade c;
        c.kind = feature_kind::haar;
        auto size = child(root, "size");
        if (!size) return size.error();
        auto st = numbers(**size);
        if (!st) return st.error();
        if (st->size() != 2) return bad(**size, "expected \"width height\"");
        auto width = integer(**size, (*st)[0]);  // "width height", as OpenCV 4.6 reads it
        if (!width) return width.error();
        auto height = integer(**size, (*st)[1]);
        if (!height) return height.error();
        c.window = {*width, *height};
        if (c.window.width <= 0 || c.window.height <= 0) return bad(**size, "window size must be positive");
        auto stages = items(root, "stages");
        if (!stages) return stages.error();
        for (const element* stage_node : *stages) {
            cascade_stage stage;
            const element* thr = stage_node->find("stage_threshold");
            if (!thr) return bad(*stage_node, "stage " + std::to_string(c.stages.size()) + ": missing <stage_threshold>");
            auto threshold = one_real(*thr);
            if (!threshold) return threshold.error();
            stage.threshold = static_cast<float>(*threshold) - stage_threshold_epsilon;
            stage.first_tree = static_cast<int>(c.trees.size());
            auto trees = child(*stage_node, "trees");
            if (!trees) return trees.error();
            auto tree_list = items(**trees);
            if (!tree_list) return tree_list.error();
            for (const element* tree_el : *tree_list)
                if (auto r = read_old_tree(*tree_el, c); !r) return r.error();
            stage.tree_count = static_cast<int>(c.trees.size()) - stage.first_tree;
            if (stage.tree_count == 0) return bad(**trees, "stage " + std::to_string(c.stages.size()) + " has no trees");
            c.stages.push_back(stage);
        }
        return c;
    }

    // One tree of the old format: its nodes, each with its own feature, threshold and a
    // <left_val>/<right_val> leaf or a <left_node>/<right_node> branch.
    result<void> read_old_tree(const element& tree_el, cascade& c) const {
        weak_tree tree;
        tree.first_node = static_cast<int>(c.nodes.size());
        tree.first_leaf = static_cast<int>(c.leaves.size());
        int leaves = 0;
        auto nodes = items(tree_el);
        if (!nodes) return nodes.error();
        for (const element* node_el : *nodes) {
            tree_node node;
            node.feature = static_cast<int>(c.haar_features.size());
            auto feature = child(*node_el, "feature");
            if (!feature) return feature.error();
            auto h = haar_of(**feature);
            if (!h) return h.error();
            c.haar_features.push_back(*h);
            auto threshold = child(*node_el, "threshold");
            if (!threshold) return threshold.error();
            auto t = one_real(**threshold);
            if (!t) return t.error();
            node.threshold = static_cast<float>(*t);
            const auto branch = [&](const char* value_name, const char* node_name) -> result<int> {
                if (const element* v = node_el->find(value_name)) {
                    auto leaf = one_real(*v);
                    if (!leaf) return leaf.error();
                    c.leaves.push_back(static_cast<float>(*leaf));
                    return -(leaves++);
                }
                if (const element* n = node_el->find(node_name)) return one_int(*n);
                return bad(*node_el, std::string("missing <") + value_name + "> or <" + node_name + ">");
            };
            auto left = branch("left_val", "left_node");
            if (!left) return left.error();
            auto right = branch("right_val", "right_node");
            if (!right) return right.error();
            node.left = *left;
            node.right = *right;
            c.nodes.push_back(node);
        }
        tree.node_count = static_cast<int>(c.nodes.size()) - tree.first_node;
        if (tree.node_count == 0) return bad(tree_el, "empty tree");
        if (leaves != tree.node_count + 1)
            return bad(tree_el, "a tree of " + std::to_string(tree.node_count) + " nodes needs " +
                                    std::to_string(tree.node_count + 1) + " leaves, found " + std::to_string(leaves));
        c.trees.push_back(tree);
        return {};
    }

private:
    std::string source_;
};

}  // namespace detail::cascade_xml

/// Parses cascade XML text; `source` names it in error messages ("<source>:<line>: <element>:
/// what"). The cascade, validated, or the error.
inline result<cascade> try_parse_cascade(std::string_view text, const std::string& source = "cascade") {
    using detail::cascade_xml::element;
    auto doc = detail::xml::parse(text, source);
    if (!doc) return doc.error();
    const detail::cascade_xml::reader r(source);
    // cv::FileStorage's first top-level node: the first element inside <opencv_storage>.
    if (doc->name != "opencv_storage") return r.bad(*doc, "expected <opencv_storage> as the root element");
    if (doc->children.empty()) return r.bad(*doc, "no cascade inside");
    const element& root = doc->children.front();
    auto c = root.find("stageType")                       ? r.read_new(root)
             : (root.find("stages") && root.find("size")) ? r.read_old(root)
                                                          : result<cascade>(r.bad(root,
                                                                "neither an opencv-cascade-classifier (no <stageType>) nor an "
                                                                "old haartraining cascade (no <size> and <stages>)"));
    if (!c) return c;
    if (auto v = try_validate(*c, source); !v) return v.error();
    return c;
}

/// try_parse_cascade's cascade; fails with its error.
inline cascade parse_cascade(std::string_view text, const std::string& source = "cascade") {
    return try_parse_cascade(text, source).value();
}

/// Reads a cascade file: OpenCV XML (either format) or the vigil cascade format of
/// vigil/haar/binary.hpp, told apart by the .vgc magic bytes. The cascade, or the error when the
/// file cannot be read or is malformed.
inline result<cascade> try_load_cascade(const std::filesystem::path& path) {
    auto bytes = try_read_file(path, "load_cascade");
    if (!bytes) return bytes.error();
    if (is_cascade_binary(bytes_of(*bytes))) return try_decode_cascade(bytes_of(*bytes), path.string());
    return try_parse_cascade(*bytes, path.string());
}

/// try_load_cascade's cascade; fails with its error.
inline cascade load_cascade(const std::filesystem::path& path) { return try_load_cascade(path).value(); }

}  // namespace vigil::inline VIGIL_ABI
