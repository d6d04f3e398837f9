// The documents' pictures as a tested contract: every picture README.md and docs/*.md show
// from docs/images/ is tied by a marker (tests/doc_markdown.h: `image`, `images`) to the
// command of the documents that makes it, usually the one in its caption. Each such command is
// run here in a copy of the tree and what it writes is compared with the committed picture:
//
//   rasterizer, OpenGL and texture pictures: every pixel within 2/255 in every channel (the
//   same build gives the same bytes; the bound leaves room for another compiler's or Mesa's
//   last bits);
//   path-traced pictures: at most 0.1 % of the pixels beyond 2/255. The tracer is deterministic
//   for a seed and a sample count, whatever the thread count: the same build gives the same
//   bytes (measured here: no pixel differs); another build or CPU (Embree's kernels for another
//   vector width, another libm) may move a hit by an ulp, which changes the rest of that one
//   path, so a few pixels may move by up to a sample's weight. They take minutes on two cores,
//   so they are compared only with SENCA_DOC_IMAGES_ALL=1; otherwise each runs at --spp 1, which
//   checks that it works and writes a picture of the committed size.
//
// scripts/make-doc-images.sh makes the pictures from the same commands: this program prints
// its script (`docs_images_test --print-script [NAME...]`).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "core/image_file.h"
#include "doc_markdown.h"
#include "test_support.h"

namespace senca {
namespace {

namespace fs = std::filesystem;

constexpr int kSecondsPerRecipe = 600;
constexpr int kTolerance = 2;                 // in 8-bit codes, per channel
constexpr double kTracedOutlierShare = 0.001;  // of a path-traced picture's pixels beyond it

// One way of making pictures: commands run from the tree's root, and the pictures they make.
struct Recipe {
    std::string name;   // for the test's name: "demo", "passes_demo_ambient", "textures"
    std::string where;  // "README.md:13": the marker's line
    std::string script;
    std::vector<std::string> pictures;  // from the root: docs/images/demo.png
    std::string skip;                   // the reason it is not made by a command here
    std::string needs;                  // made only where this file exists (build/... in the build folder)
    bool traced = false;                // runs the path tracer
};

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string test_name_of(std::string path) {
    if (path.rfind("docs/images/", 0) == 0) path = path.substr(12);
    if (fs::path(path).extension() == ".png") path = path.substr(0, path.size() - 4);
    for (char& c : path)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return path;
}

// What a command writes: its -o files, and with --passes the pass files beside each.
std::vector<std::string> files_written(const std::string& command) {
    std::vector<std::string> files = doc::outputs_of(command);
    if (std::regex_search(command, std::regex(R"((^|\s)--passes\b)"))) {
        const std::vector<std::string> outputs = files;
        for (const std::string& out : outputs) {
            const fs::path p(out);
            for (const char* pass : {"ambient", "diffuse", "specular", "emission", "reflection", "background"})
                files.push_back((p.parent_path() / (p.stem().string() + "-" + pass + p.extension().string())).generic_string());
        }
    }
    return files;
}

// The command with its one -o file renamed.
std::string with_output(const std::string& command, const std::string& path, std::string* problem) {
    static const std::regex output(R"(((?:^|\s)(?:-o|--output)(?:\s+|=))([^\s;|&]+))");
    std::vector<std::smatch> found;
    for (auto it = std::sregex_iterator(command.begin(), command.end(), output); it != std::sregex_iterator(); ++it)
        found.push_back(*it);
    if (found.size() != 1) {
        *problem = "the command names " + std::to_string(found.size()) + " outputs, not one";
        return command;
    }
    const std::smatch& m = found[0];
    return command.substr(0, size_t(m.position(2))) + path + command.substr(size_t(m.position(2) + m.length(2)));
}

bool is_traced(const std::string& script) {
    static const std::regex trace(R"(--backend(\s+|=)trace\b|--backends(\s+|=)\S*\btrace\b)");
    // A picture made by a program of its own (the lecture figure's script) has a traced panel.
    return std::regex_search(script, trace) || script.find("senca ") == std::string::npos;
}

struct Recipes {
    std::vector<Recipe> recipes;
    std::vector<std::string> problems;          // markers that do not resolve, pictures without one
    std::vector<std::string> shown_elsewhere;   // pictures shown but outside docs/images (none now)
    std::set<std::string> shown;                // every picture the documents show
};

// The recipes of every marker of the documents, in the documents' order (README.md first: the
// pictures of docs/ may read its pictures, as textures.md's image node reads demo.png).
Recipes find_recipes() {
    Recipes r;
    const std::vector<doc::Document> documents = doc::read_documents(test::source_dir());
    for (const doc::Document& d : documents)
        for (const doc::Picture& p : d.pictures) r.shown.insert(p.path);
    std::map<std::string, std::string> made_by;  // picture -> where
    const auto add = [&](Recipe recipe) {
        for (Recipe& seen : r.recipes)
            if (seen.script == recipe.script && recipe.skip.empty() && seen.skip.empty()) {
                seen.pictures.insert(seen.pictures.end(), recipe.pictures.begin(), recipe.pictures.end());
                return;
            }
        r.recipes.push_back(recipe);
    };
    for (const doc::Document& d : documents) {
        struct Candidate {
            std::string text;
            std::vector<std::string> files;  // what it writes
        };
        std::vector<Candidate> candidates;
        for (const doc::Block& b : d.blocks)
            if (b.language == "sh" || b.language == "bash")
                for (const doc::Command& c : doc::split_commands(b.text, b.line)) candidates.push_back({doc::trim(c.text), {}});
        for (const doc::InlineCommand& s : d.spans) candidates.push_back({s.text, {}});
        for (Candidate& c : candidates)
            if (c.text.find("-o") != std::string::npos) c.files = files_written(c.text);
        for (const doc::Marker& m : d.markers) {
            const std::string where = d.file + ":" + std::to_string(m.line);
            if (m.verb == "images") {
                const doc::Block* block = nullptr;
                for (const doc::Block& b : d.blocks)
                    for (const doc::Marker& own : b.markers)
                        if (own.line == m.line) block = &b;
                if (!block) {
                    r.problems.push_back(where + ": 'images' without a block after it");
                    continue;
                }
                Recipe recipe;
                recipe.where = where;
                recipe.name = test_name_of(m.arguments);
                recipe.script = block->text;
                for (const std::string& p : r.shown)
                    if (fs::path(p).parent_path().generic_string() == m.arguments) recipe.pictures.push_back(p);
                if (recipe.pictures.empty()) r.problems.push_back(where + ": no picture shown in " + m.arguments);
                recipe.traced = is_traced(recipe.script);
                add(recipe);
                continue;
            }
            if (m.verb != "image") continue;
            std::istringstream words(m.arguments);
            Recipe recipe;
            recipe.where = where;
            std::string path, word;
            words >> path;
            recipe.name = test_name_of(path);
            recipe.pictures = {path};
            while (words >> word) {
                if (word == "skip") {
                    std::getline(words, recipe.skip);
                    recipe.skip = doc::trim(recipe.skip);
                    if (recipe.skip.empty()) recipe.skip = "(no reason given)";
                } else if (word == "needs") {
                    words >> recipe.needs;
                } else {
                    r.problems.push_back(where + ": unknown word '" + word + "' in the image marker");
                }
            }
            if (!r.shown.count(path)) r.problems.push_back(where + ": " + path + " is not shown by the documents");
            if (recipe.skip.empty()) {
                std::set<std::string> texts;
                for (const Candidate& c : candidates) {
                    if (!m.prefix.empty()) {
                        if (c.text.rfind(m.prefix, 0) == 0) texts.insert(c.text);
                    } else {
                        for (const std::string& f : c.files)
                            if (f == path) texts.insert(c.text);
                    }
                }
                if (texts.size() != 1) {
                    r.problems.push_back(where + ": " + std::to_string(texts.size()) + " commands of " + d.file +
                                         (m.prefix.empty() ? " write " + path : " start with '" + m.prefix + "'") +
                                         ", not one");
                    continue;
                }
                std::string problem;
                recipe.script = m.prefix.empty() ? *texts.begin() : with_output(*texts.begin(), path, &problem);
                if (!problem.empty()) {
                    r.problems.push_back(where + ": " + problem);
                    continue;
                }
                recipe.script += "\n";
                recipe.traced = is_traced(recipe.script);
            }
            add(recipe);
        }
    }
    for (const Recipe& recipe : r.recipes)
        for (const std::string& p : recipe.pictures) {
            if (made_by.count(p)) r.problems.push_back(recipe.where + ": " + p + " is made at " + made_by[p] + " too");
            made_by[p] = recipe.where;
        }
    for (const std::string& p : r.shown) {
        if (p.rfind("docs/images/", 0) != 0) {
            r.shown_elsewhere.push_back(p);
            continue;
        }
        if (!made_by.count(p)) r.problems.push_back(p + " is shown, but no image marker says how it is made");
    }
    return r;
}

const Recipes& recipes() {
    static const Recipes r = find_recipes();
    return r;
}

fs::path build_dir() { return fs::path(SENCA_EXECUTABLE).parent_path(); }

// The file a `needs` names: build/... in the build folder, others in the source tree.
fs::path needed_file(const std::string& needs) {
    if (needs.rfind("build/", 0) == 0) return build_dir() / needs.substr(6);
    return fs::path(test::source_dir()) / needs;
}

// The shell script that runs a recipe's commands from the root (a word of the shell, quoted)
// with the build folder on the PATH.
std::string recipe_script(const std::string& commands, const std::string& quoted_root) {
    return "export PATH=" + shell_quote(build_dir().string()) + ":\"$PATH\"\n" + "cd " + quoted_root +
           " || exit 101\nset -e\n" + commands;
}

// How two pictures of the same size differ, in 8-bit codes.
struct Difference {
    int width = 0, height = 0;
    int largest = 0;    // over every pixel and channel
    size_t beyond = 0;  // pixels with a channel beyond kTolerance

    double share() const { return double(beyond) / double(std::max(1, width * height)); }
    bool within_tolerance(bool traced) const { return traced ? share() <= kTracedOutlierShare : beyond == 0; }
    std::string text() const {
        char s[160];
        std::snprintf(s, sizeof s, "%dx%d, largest difference %d/255, %zu pixels beyond %d/255 (%.4f %%)", width, height,
                      largest, beyond, kTolerance, 100.0 * share());
        return s;
    }
};

Difference difference(const Image& a, const Image& b) {
    Difference d;
    d.width = a.width;
    d.height = a.height;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int(std::lround(a.pixels[i][c] * 255.0f)) -
                                             int(std::lround(b.pixels[i][c] * 255.0f))));
        d.largest = std::max(d.largest, worst);
        d.beyond += worst > kTolerance;
    }
    return d;
}

// ---- The test ----

bool all_pictures() {
    const char* all = std::getenv("SENCA_DOC_IMAGES_ALL");
    return all && std::string(all) == "1";
}

void PrintTo(const Recipe& r, std::ostream* os) { *os << r.where; }

class DocsImages : public ::testing::TestWithParam<Recipe> {};

TEST(DocsImagesMarkers, EveryPictureShownHasTheCommandThatMakesIt) {
    const Recipes& r = recipes();
    for (const std::string& p : r.problems) ADD_FAILURE() << p;
    EXPECT_TRUE(r.shown_elsewhere.empty()) << r.shown_elsewhere.front() << ": a picture outside docs/images";
    // Pictures in docs/images that no document shows (kept, but nothing says how they are made).
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(test::source_dir()) / "docs/images")) {
        const std::string p = fs::relative(entry.path(), test::source_dir()).generic_string();
        if (entry.path().extension() == ".png" && !r.shown.count(p)) std::printf("not shown by the documents: %s\n", p.c_str());
    }
    // A misspelt verb would be a marker that nothing reads.
    const std::set<std::string> verbs = {"skip", "smaller", "exit", "save", "material", "add-to", "node", "image", "images"};
    for (const doc::Document& d : doc::read_documents(test::source_dir()))
        for (const doc::Marker& m : d.markers)
            EXPECT_TRUE(verbs.count(m.verb)) << d.file << ":" << m.line << ": unknown doc-test marker '" << m.verb << "'";
    int made = 0, skipped = 0;
    for (const Recipe& recipe : r.recipes) (recipe.skip.empty() ? made : skipped) += int(recipe.pictures.size());
    std::printf("%d pictures made by the documents' commands, %d not (their markers say why)\n", made, skipped);
    EXPECT_GT(made, 50);
}

// The pieces the markers are resolved with, on text of their own.
TEST(DocsImagesMarkers, OutputsRenamedPassesFoundAndTracedCommandsTold) {
    std::string problem;
    EXPECT_EQ(with_output("senca render a.toml -o a.png --spp 4   # a comment", "docs/images/x.png", &problem),
              "senca render a.toml -o docs/images/x.png --spp 4   # a comment");
    EXPECT_EQ(problem, "");
    with_output("senca render a.toml", "x.png", &problem);
    EXPECT_EQ(problem, "the command names 0 outputs, not one");
    const std::vector<std::string> passes = files_written("senca render s.toml --passes -o d/p.png");
    ASSERT_EQ(passes.size(), 7u);
    EXPECT_EQ(passes[0], "d/p.png");
    EXPECT_EQ(passes[1], "d/p-ambient.png");
    EXPECT_EQ(passes[6], "d/p-background.png");
    EXPECT_EQ(files_written("senca render s.toml -o d/p.png").size(), 1u);
    EXPECT_TRUE(is_traced("senca render s.toml --backend trace --spp 4 -o x.png\n"));
    EXPECT_TRUE(is_traced("senca compare s.toml --backends raster,trace -o x.png\n"));
    EXPECT_FALSE(is_traced("senca compare s.toml --backends raster,gl -o x.png\n"));
    EXPECT_FALSE(is_traced("cd docs\nsenca texture n.toml -o n.png\n"));
    EXPECT_EQ(test_name_of("docs/images/tone-maps/cornell-aces.png"), "tone_maps_cornell_aces");
    Image a(2, 1, Color(0.4f)), b = a;
    EXPECT_TRUE(difference(a, b).within_tolerance(false));
    b.pixels[1] = Color(0.4f + 2.2f / 255.0f);  // 2 codes
    EXPECT_TRUE(difference(a, b).within_tolerance(false));
    b.pixels[1] = Color(0.4f + 3.0f / 255.0f);
    EXPECT_EQ(difference(a, b).largest, 3);
    EXPECT_FALSE(difference(a, b).within_tolerance(false));
    EXPECT_FALSE(difference(a, b).within_tolerance(true));  // half of the pixels
}

TEST_P(DocsImages, RenderAsCommitted) {
    const Recipe& recipe = GetParam();
    if (!recipe.skip.empty()) GTEST_SKIP() << recipe.where << ": " << recipe.pictures.front() << ": " << recipe.skip;
    if (!recipe.needs.empty() && !fs::exists(needed_file(recipe.needs)))
        GTEST_SKIP() << recipe.where << ": " << recipe.pictures.front() << " needs " << recipe.needs
                     << ", which is not there";
    const bool compare = !recipe.traced || all_pictures();
    std::string commands = recipe.script;
    if (!compare && recipe.script.find("senca ") == std::string::npos)
        GTEST_SKIP() << recipe.where << ": " << recipe.pictures.front()
                     << ": a program's figure with a path-traced panel, made and compared only with SENCA_DOC_IMAGES_ALL=1";
    if (!compare) {
        std::printf("%s: path traced, compared only with SENCA_DOC_IMAGES_ALL=1 (it takes minutes on two cores): run "
                    "at --spp 1, its size checked\n",
                    recipe.where.c_str());
        commands = doc::made_smaller(commands, "--spp 1");
    }
    const std::string root = doc::copy_of_tree();
    const std::string script = test::write_file(test::scratch_dir(), "recipe.sh", recipe_script(commands, shell_quote(root)));
    const auto start = std::chrono::steady_clock::now();
    const test::CommandResult run = test::run_command("timeout -k 5 " + std::to_string(kSecondsPerRecipe) + " bash " +
                                                      shell_quote(script) + " </dev/null");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s: %.1f s\n", recipe.where.c_str(), seconds);
    ASSERT_EQ(run.exit_code, 0) << recipe.where << ":\n" << run.output << "\nthe script:\n" << test::read_bytes(script);
    for (const std::string& picture : recipe.pictures) {
        const fs::path made = fs::path(root) / picture, committed = fs::path(test::source_dir()) / picture;
        ASSERT_TRUE(fs::exists(made)) << recipe.where << ": the commands wrote no " << picture;
        const Image a = read_image(made.string(), OutputEncoding::Linear);
        const Image b = read_image(committed.string(), OutputEncoding::Linear);
        ASSERT_EQ(a.width, b.width) << picture << ": the command's picture is not the committed one's size";
        ASSERT_EQ(a.height, b.height) << picture << ": the command's picture is not the committed one's size";
        if (!compare) continue;
        const Difference d = difference(a, b);
        std::printf("%s: %s: %s\n", recipe.where.c_str(), picture.c_str(), d.text().c_str());
        EXPECT_TRUE(d.within_tolerance(recipe.traced))
            << picture << ": differs from what its command makes (" << d.text()
            << "); make it again: scripts/make-doc-images.sh " << picture;
    }
}

INSTANTIATE_TEST_SUITE_P(Docs, DocsImages, ::testing::ValuesIn(recipes().recipes),
                         [](const ::testing::TestParamInfo<Recipe>& info) { return info.param.name; });

// ---- The script of scripts/make-doc-images.sh ----

bool selected(const Recipe& recipe, const std::string& picture, const std::vector<std::string>& names) {
    if (names.empty()) return true;
    for (const std::string& n : names)
        if (n == picture || n == recipe.name || test_name_of(n) == test_name_of(picture) ||
            n == fs::path(picture).stem().string())
            return true;
    return false;
}

int print_script(const std::vector<std::string>& names) {
    const Recipes& r = recipes();
    for (const std::string& p : r.problems) std::cerr << "docs_images_test: " << p << "\n";
    std::set<std::string> matched;
    std::string out =
        "# Made by docs_images_test --print-script from the image markers of README.md and docs/*.md.\n"
        "set -euo pipefail\n"
        "root=" + shell_quote(test::source_dir()) + "\n"
        "scratch=$(mktemp -d)\n"
        "trap 'rm -rf \"$scratch\"' EXIT\n"
        "cp -r \"$root/scenes\" \"$root/docs\" \"$scratch/\"\n"
        "ln -s " + shell_quote(build_dir().string()) + " \"$scratch/build\"\n";
    for (const Recipe& recipe : r.recipes) {
        std::vector<std::string> pictures;
        for (const std::string& p : recipe.pictures)
            if (selected(recipe, p, names)) pictures.push_back(p);
        if (pictures.empty()) continue;
        for (const std::string& n : names)
            for (const std::string& p : pictures)
                if (selected(recipe, p, {n})) matched.insert(n);
        std::string list;
        for (const std::string& p : pictures) list += " " + p;
        if (!recipe.skip.empty()) {
            out += "echo " + shell_quote("not made:" + list + ": " + recipe.skip) + "\n";
            continue;
        }
        std::string body = "echo " + shell_quote("== " + recipe.where + ":" + list) + "\n" +
                           "start=$SECONDS\n" + "(\n" + recipe_script(recipe.script, "\"$scratch\"") + ")\n";
        // A picture within the test's tolerance of the committed one is kept as it is: a rerun
        // rewrites no file for its last bits (SENCA_DOC_IMAGES_FORCE=1 writes every one).
        for (const std::string& p : pictures)
            body += "if [ \"${SENCA_DOC_IMAGES_FORCE:-}\" != 1 ] && [ -e \"$root/" + p + "\" ] && " +
                    shell_quote((build_dir() / "docs_images_test").string()) + " --same \"$scratch/" + p + "\" \"$root/" +
                    p + "\"" + (recipe.traced ? " --traced" : "") + "; then\n  echo \"   kept " + p +
                    ": within the test's tolerance of the new one\"\nelse\n  cp \"$scratch/" + p + "\" \"$root/" + p +
                    "\"\n  echo \"   wrote " + p + "\"\nfi\n";
        body += "echo \"   $((SECONDS - start)) s\"\n";
        if (!recipe.needs.empty())
            body = "if [ -e " + shell_quote(needed_file(recipe.needs).string()) + " ]; then\n" + body + "else\n  echo " +
                   shell_quote("not made:" + list + ": needs " + recipe.needs + ", which is not there") +
                   "\nfi\n";
        out += body;
    }
    for (const std::string& n : names)
        if (!matched.count(n)) {
            std::cerr << "docs_images_test: no picture of the documents is called " << n << "\n";
            return 2;
        }
    std::cout << out;
    return r.problems.empty() ? 0 : 1;
}

}  // namespace
}  // namespace senca

int main(int argc, char** argv) {
    if (argc >= 2 && std::string(argv[1]) == "--print-script") {
        return senca::print_script(std::vector<std::string>(argv + 2, argv + argc));
    }
    // --same A B [--traced]: whether picture A is within the test's tolerance of B (status 0).
    if (argc >= 4 && std::string(argv[1]) == "--same") {
        try {
            const senca::Image a = senca::read_image(argv[2], senca::OutputEncoding::Linear);
            const senca::Image b = senca::read_image(argv[3], senca::OutputEncoding::Linear);
            if (a.width != b.width || a.height != b.height) return 1;
            return senca::difference(a, b).within_tolerance(argc >= 5 && std::string(argv[4]) == "--traced") ? 0 : 1;
        } catch (const std::exception& e) {
            std::cerr << "docs_images_test: " << e.what() << "\n";
            return 2;
        }
    }
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
