// Loading OpenCV cascade XML: the `opencv-cascade-classifier` format (HAAR and LBP features,
// stageType BOOST) and the old haartraining format (<size>, <stages>/<trees>, e.g. vehicle
// cascades in the wild). Values are converted exactly as cv::CascadeClassifier converts them
// (float thresholds and leaves, stage thresholds minus 1e-5f), so detections match OpenCV's.
// Every malformed input throws vigil::error naming the file, the line and the element.
// load_cascade also reads the vigil cascade format (vigil/haar/binary.hpp).
#pragma once

#include <cmath>
#include <cstdint>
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

class reader {
public:
    explicit reader(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void bad(const element& e, const std::string& what) const {
        fail(source_ + ":" + std::to_string(e.line) + ": <" + e.name + ">: " + what);
    }
    const element& child(const element& e, std::string_view name) const {
        const element* c = e.find(name);
        if (!c) bad(e, "missing <" + std::string(name) + ">");
        return *c;
    }
    std::vector<std::string_view> numbers(const element& e) const {
        if (!e.children.empty()) bad(e, "expected numbers, found the element <" + e.children.front().name + ">");
        return xml::tokens(e.text);
    }
    double real(const element& e, std::string_view token) const {
        double v = 0;
        if (!xml::to_double(token, v)) bad(e, "'" + std::string(token) + "' is not a number");
        if (!std::isfinite(v)) bad(e, "'" + std::string(token) + "' is not finite");
        return v;
    }
    int integer(const element& e, std::string_view token) const {
        long long v = 0;
        if (!xml::to_int(token, v)) bad(e, "'" + std::string(token) + "' is not an integer");
        if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
            bad(e, "'" + std::string(token) + "' does not fit in 32 bits");
        return static_cast<int>(v);
    }
    double one_real(const element& e) const {
        const auto t = numbers(e);
        if (t.size() != 1) bad(e, "expected one number, found " + std::to_string(t.size()));
        return real(e, t.front());
    }
    int one_int(const element& e) const {
        const auto t = numbers(e);
        if (t.size() != 1) bad(e, "expected one integer, found " + std::to_string(t.size()));
        return integer(e, t.front());
    }
    std::string word(const element& e) const {
        const auto t = numbers(e);
        if (t.size() != 1) bad(e, "expected one word");
        return std::string(t.front());
    }
    /// The <_> items of a sequence element.
    std::vector<const element*> items(const element& seq) const {
        std::vector<const element*> out;
        for (const auto& c : seq.children) {
            if (c.name != "_") bad(c, "expected a sequence item <_> inside <" + seq.name + ">");
            out.push_back(&c);
        }
        return out;
    }
    // A rectangle "x y w h [weight]" given as the text of `e`.
    weighted_rect rect_of(const element& e, bool weighted) const {
        const auto t = numbers(e);
        if (t.size() != (weighted ? 5u : 4u))
            bad(e, std::string("expected \"x y width height") + (weighted ? " weight\"" : "\"") + ", found " +
                       std::to_string(t.size()) + " numbers");
        weighted_rect r;
        r.box = {integer(e, t[0]), integer(e, t[1]), integer(e, t[2]), integer(e, t[3])};
        if (weighted) r.weight = static_cast<float>(real(e, t[4]));
        return r;
    }
    haar_feature haar_of(const element& f) const {
        haar_feature out;
        const element& rects = child(f, "rects");
        const auto list = items(rects);
        if (list.size() < 2 || list.size() > 3) bad(rects, "expected 2 or 3 rectangles, found " + std::to_string(list.size()));
        for (const element* r : list) out.rects[static_cast<std::size_t>(out.count++)] = rect_of(*r, true);
        if (const element* t = f.find("tilted")) out.tilted = one_int(*t) != 0;
        return out;
    }

    // ---- the opencv-cascade-classifier format (cv::CascadeClassifierImpl::Data::read) ----
    cascade read_new(const element& root) const {
        cascade c;
        const element& stage_type = child(root, "stageType");
        if (word(stage_type) != "BOOST") bad(stage_type, "only BOOST cascades are supported, got " + word(stage_type));
        const element& feature_type = child(root, "featureType");
        const std::string kind = word(feature_type);
        if (kind == "HAAR") c.kind = feature_kind::haar;
        else if (kind == "LBP") c.kind = feature_kind::lbp;
        else bad(feature_type, "feature type " + kind + " is not supported (expected HAAR or LBP)");
        c.window = {one_int(child(root, "width")), one_int(child(root, "height"))};
        if (c.window.width <= 0 || c.window.height <= 0) bad(root, "window size must be positive");
        const element& params = child(root, "featureParams");
        c.categories = one_int(child(params, "maxCatCount"));
        if (c.categories < 0 || c.categories > 4096) bad(params, "maxCatCount out of range");
        const int words = c.subset_words();
        const std::size_t node_step = 3 + static_cast<std::size_t>(c.categories > 0 ? words : 1);

        for (const element* st : items(child(root, "stages"))) {
            cascade_stage stage;
            const element* thr = st->find("stageThreshold");
            if (!thr) bad(*st, "stage " + std::to_string(c.stages.size()) + ": missing <stageThreshold>");
            stage.threshold = static_cast<float>(one_real(*thr)) - stage_threshold_epsilon;
            stage.first_tree = static_cast<int>(c.trees.size());
            const element& weak = child(*st, "weakClassifiers");
            for (const element* w : items(weak)) {
                const element& internal = child(*w, "internalNodes");
                const element& leaf_values = child(*w, "leafValues");
                const auto nt = numbers(internal);
                const auto lt = numbers(leaf_values);
                if (nt.empty() || nt.size() % node_step != 0)
                    bad(internal, "expected a multiple of " + std::to_string(node_step) + " numbers, found " +
                                      std::to_string(nt.size()));
                weak_tree tree;
                tree.first_node = static_cast<int>(c.nodes.size());
                tree.node_count = static_cast<int>(nt.size() / node_step);
                tree.first_leaf = static_cast<int>(c.leaves.size());
                if (lt.size() != static_cast<std::size_t>(tree.node_count) + 1)
                    bad(leaf_values, "expected " + std::to_string(tree.node_count + 1) + " leaf values, found " +
                                         std::to_string(lt.size()));
                for (std::size_t i = 0; i < nt.size(); i += node_step) {
                    tree_node node;
                    node.left = integer(internal, nt[i]);
                    node.right = integer(internal, nt[i + 1]);
                    node.feature = integer(internal, nt[i + 2]);
                    if (c.categories > 0) {
                        for (int k = 0; k < words; ++k) c.subsets.push_back(integer(internal, nt[i + 3 + static_cast<std::size_t>(k)]));
                    } else {
                        node.threshold = static_cast<float>(real(internal, nt[i + 3]));
                    }
                    c.nodes.push_back(node);
                }
                for (const auto t : lt) c.leaves.push_back(static_cast<float>(real(leaf_values, t)));
                c.trees.push_back(tree);
            }
            stage.tree_count = static_cast<int>(c.trees.size()) - stage.first_tree;
            if (stage.tree_count == 0) bad(weak, "stage " + std::to_string(c.stages.size()) + " has no weak classifiers");
            c.stages.push_back(stage);
        }
        for (const element* f : items(child(root, "features"))) {
            if (c.kind == feature_kind::haar) c.haar_features.push_back(haar_of(*f));
            else c.lbp_features.push_back({rect_of(child(*f, "rect"), false).box});
        }
        return c;
    }

    // ---- the old haartraining format, converted as cv::CascadeClassifier does in memory ----
    cascade read_old(const element& root) const {
        cascade c;
        c.kind = feature_kind::haar;
        const element& size = child(root, "size");
        const auto st = numbers(size);
        if (st.size() != 2) bad(size, "expected \"width height\"");
        c.window = {integer(size, st[0]), integer(size, st[1])};  // "width height", as OpenCV 4.6 reads it
        if (c.window.width <= 0 || c.window.height <= 0) bad(size, "window size must be positive");
        for (const element* stage_node : items(child(root, "stages"))) {
            cascade_stage stage;
            const element* thr = stage_node->find("stage_threshold");
            if (!thr) bad(*stage_node, "stage " + std::to_string(c.stages.size()) + ": missing <stage_threshold>");
            stage.threshold = static_cast<float>(one_real(*thr)) - stage_threshold_epsilon;
            stage.first_tree = static_cast<int>(c.trees.size());
            const element& trees = child(*stage_node, "trees");
            for (const element* tree_el : items(trees)) {
                weak_tree tree;
                tree.first_node = static_cast<int>(c.nodes.size());
                tree.first_leaf = static_cast<int>(c.leaves.size());
                int leaves = 0;
                for (const element* node_el : items(*tree_el)) {
                    tree_node node;
                    node.feature = static_cast<int>(c.haar_features.size());
                    c.haar_features.push_back(haar_of(child(*node_el, "feature")));
                    node.threshold = static_cast<float>(one_real(child(*node_el, "threshold")));
                    const auto branch = [&](const char* value_name, const char* node_name) {
                        if (const element* v = node_el->find(value_name)) {
                            c.leaves.push_back(static_cast<float>(one_real(*v)));
                            return -(leaves++);
                        }
                        if (const element* n = node_el->find(node_name)) return one_int(*n);
                        bad(*node_el, std::string("missing <") + value_name + "> or <" + node_name + ">");
                    };
                    node.left = branch("left_val", "left_node");
                    node.right = branch("right_val", "right_node");
                    c.nodes.push_back(node);
                }
                tree.node_count = static_cast<int>(c.nodes.size()) - tree.first_node;
                if (tree.node_count == 0) bad(*tree_el, "empty tree");
                if (leaves != tree.node_count + 1)
                    bad(*tree_el, "a tree of " + std::to_string(tree.node_count) + " nodes needs " +
                                      std::to_string(tree.node_count + 1) + " leaves, found " + std::to_string(leaves));
                c.trees.push_back(tree);
            }
            stage.tree_count = static_cast<int>(c.trees.size()) - stage.first_tree;
            if (stage.tree_count == 0) bad(trees, "stage " + std::to_string(c.stages.size()) + " has no trees");
            c.stages.push_back(stage);
        }
        return c;
    }

private:
    std::string source_;
};

}  // namespace detail::cascade_xml

/// Parses cascade XML text; `source` names it in error messages. Throws vigil::error.
inline cascade parse_cascade(std::string_view text, const std::string& source = "cascade") {
    using detail::cascade_xml::element;
    const element doc = detail::xml::parse(text, source);
    const detail::cascade_xml::reader r(source);
    // cv::FileStorage's first top-level node: the first element inside <opencv_storage>.
    if (doc.name != "opencv_storage") r.bad(doc, "expected <opencv_storage> as the root element");
    if (doc.children.empty()) r.bad(doc, "no cascade inside");
    const element& root = doc.children.front();
    cascade c;
    if (root.find("stageType")) c = r.read_new(root);
    else if (root.find("stages") && root.find("size")) c = r.read_old(root);
    else r.bad(root, "neither an opencv-cascade-classifier (no <stageType>) nor an old haartraining cascade (no <size> and <stages>)");
    validate(c, source);
    return c;
}

/// Reads a cascade file: OpenCV XML (either format) or the vigil cascade format of
/// vigil/haar/binary.hpp, told apart by the .vgc magic bytes. Throws vigil::error when the file
/// cannot be read or is malformed.
inline cascade load_cascade(const std::string& path) {
    const std::string bytes = read_file(path, "load_cascade");
    if (is_cascade_binary(bytes_of(bytes))) return decode_cascade(bytes_of(bytes), path);
    return parse_cascade(bytes, path);
}

}  // namespace vigil::inline VIGIL_ABI
