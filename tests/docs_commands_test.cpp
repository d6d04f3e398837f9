// The documents as a tested contract: every shell command of README.md and docs/*.md (each
// ```sh and ```bash block, and each inline `senca ...` span that is a whole command) runs as
// a user types it after the README's `export PATH="$PWD/build:$PATH"`, in a copy of the tree
// (scenes/, docs/, bench/scenes/, build/ the build folder), and must exit as the text says (0, or a block's
// `exit N` marker for its last command), within a time limit, writing every file it names with
// -o as a readable, non-empty image. Markers in the documents (tests/doc_markdown.h) make the
// slow commands smaller and skip, with their reason, the ones a test cannot run. A command that
// writes a picture of docs/images/ named by an `image PATH` marker is left to docs_images_test,
// which runs it in full and compares the picture.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/image_file.h"
#include "doc_markdown.h"
#include "test_support.h"

namespace senca {
namespace {

namespace fs = std::filesystem;

constexpr int kSecondsPerCase = 150;  // a block or an inline command, under `timeout`

using doc::Command;
using doc::made_smaller;
using doc::outputs_of;
using doc::split_commands;

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// One case: a block or an inline command.
struct Case {
    std::string name;  // README_167
    std::string where;  // README.md:167
    std::string skip;   // the reason, when it is not run
    std::vector<Command> commands;
    std::vector<std::string> skipped;  // commands of it not run, with why
    int last_exit = 0;
};

std::string case_name(const std::string& file, int line, const char* kind) {
    std::string stem = fs::path(file).stem().string();
    for (char& c : stem)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return stem + "_" + std::to_string(line) + kind;
}

// A command skipped by a prefixed marker: its reason, else empty.
std::string skip_reason(const doc::Document& d, const std::string& text) {
    for (const doc::Marker& m : doc::markers_for(d, {}, "skip", doc::trim(text)))
        return m.arguments.empty() ? "(no reason given)" : m.arguments;
    return "";
}

// A command that makes a picture of the documents (an `image PATH` marker's, writing PATH):
// docs_images_test.cpp runs it, in full, and compares what it writes with the picture.
std::string left_to_the_images_test(const doc::Document& d, const std::string& text) {
    for (const doc::Marker& m : d.markers) {
        if (m.verb != "image" || !m.prefix.empty()) continue;
        const std::string path = m.arguments.substr(0, m.arguments.find(' '));
        for (const std::string& out : outputs_of(text))
            if (out == path) return "docs_images_test renders it and compares it with " + path;
    }
    return "";
}

std::vector<Case> all_cases() {
    std::vector<Case> cases;
    for (const doc::Document& d : doc::read_documents(test::source_dir())) {
        for (const doc::Block& b : d.blocks) {
            if (b.language != "sh" && b.language != "bash") continue;
            Case c;
            c.name = case_name(d.file, b.line, "");
            c.where = d.file + ":" + std::to_string(b.line);
            for (const doc::Marker& m : b.markers)
                if (m.verb == "skip") c.skip = m.arguments.empty() ? "(no reason given)" : m.arguments;
            for (const doc::Marker& m : b.markers)
                if (m.verb == "exit") c.last_exit = std::stoi(m.arguments);
            for (Command command : split_commands(b.text, b.line)) {
                std::string why = skip_reason(d, command.text);
                if (why.empty()) why = left_to_the_images_test(d, command.text);
                if (!why.empty()) {
                    c.skipped.push_back(doc::trim(command.text.substr(0, command.text.find('\n'))) + ": " + why);
                    continue;
                }
                for (const doc::Marker& m : doc::markers_for(d, b.markers, "smaller", doc::trim(command.text)))
                    command.text = made_smaller(command.text, m.arguments);
                c.commands.push_back(command);
            }
            cases.push_back(c);
        }
        for (const doc::InlineCommand& ic : d.commands) {
            Case c;
            c.name = case_name(d.file, ic.line, "_inline");
            c.where = d.file + ":" + std::to_string(ic.line);
            for (const Case& seen : cases)
                if (seen.name == c.name) c.name.append(1, '_').append(std::to_string(cases.size()));
            Command command{ic.line, ic.text + "\n"};
            if (const std::string why = skip_reason(d, ic.text); !why.empty()) c.skip = why;
            if (const std::string why = left_to_the_images_test(d, ic.text); !why.empty()) c.skip = why;
            for (const doc::Marker& m : doc::markers_for(d, {}, "smaller", ic.text))
                command.text = made_smaller(command.text, m.arguments);
            c.commands.push_back(command);
            cases.push_back(c);
        }
    }
    return cases;
}

// The script of a case: each command in turn in one shell (a `cd` carries on), its exit status
// and its -o files checked after it; a failure inside a loop or a list is caught by an ERR trap.
std::string script_of(const Case& c, const std::string& root) {
    std::string s = "export PATH=" + shell_quote(fs::path(SENCA_EXECUTABLE).parent_path().string()) + ":\"$PATH\"\n";
    s += "cd " + shell_quote(root) + " || exit 101\n";
    s += "__fail() { echo \"doc-test: $1\" >&2; exit 100; }\n";
    for (size_t i = 0; i < c.commands.size(); ++i) {
        const Command& command = c.commands[i];
        const int expected = i + 1 == c.commands.size() ? c.last_exit : 0;
        std::string first = doc::trim(command.text.substr(0, command.text.find('\n')));
        const std::string at = shell_quote(c.where.substr(0, c.where.find(':')) + ":" + std::to_string(command.line) + ": " + first);
        // An OpenGL command runs without the leak checker's exit check under the sanitizers, as
        // test::run_senca_on_gl runs one (its header says why).
        static const std::regex opengl(R"((--backend gl\b|--backends \S*\bgl\b|--gl\b))");
        const bool gl = std::regex_search(command.text, opengl);
        s += "__inner=\n";
        if (gl) s += "__asan=\"${ASAN_OPTIONS-}\"; export ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\"\n";
        if (expected == 0) s += "trap '__inner=\"$BASH_COMMAND (exit status $?)\"' ERR\n";
        s += command.text;
        s += "__s=$?\ntrap - ERR\n";
        if (gl) s += "export ASAN_OPTIONS=\"$__asan\"\n";
        s += "[ \"$__s\" = " + std::to_string(expected) + " ] || __fail " + at + "\" exited with status $__s, expected " +
             std::to_string(expected) + "\"\n";
        s += "[ -z \"$__inner\" ] || __fail " + at + "\": inside it, $__inner\"\n";
        if (expected == 0)
            for (const std::string& out : outputs_of(command.text))
                s += "[ -s " + out + " ] || __fail " + at + "\": wrote no " + out + "\"\n"
                     "case " + out + " in /*) echo \"doc-test-output: " + out + "\";; *) echo \"doc-test-output: $PWD/" + out +
                     "\";; esac\n";
    }
    return s;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.where; }

class DocsCommands : public ::testing::TestWithParam<Case> {};

TEST_P(DocsCommands, RunAsTheTextSays) {
    const Case& c = GetParam();
    for (const std::string& s : c.skipped) std::printf("not run: %s\n", s.c_str());
    if (!c.skip.empty()) GTEST_SKIP() << c.where << ": " << c.skip;
    if (c.commands.empty() && !c.skipped.empty()) GTEST_SKIP() << c.where << ": none of its commands is run";
    ASSERT_FALSE(c.commands.empty()) << c.where << ": a block without commands";
    const std::string root = doc::copy_of_tree();
    const std::string script = test::write_file(test::scratch_dir(), "case.sh", script_of(c, root));
    const auto start = std::chrono::steady_clock::now();
    const test::CommandResult r =
        test::run_command("timeout -k 5 " + std::to_string(kSecondsPerCase) + " bash " + shell_quote(script) + " </dev/null");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s: %.1f s\n", c.where.c_str(), seconds);
    ASSERT_NE(r.exit_code, 124) << c.where << ": still running after " << kSecondsPerCase << " s\n" << r.output;
    ASSERT_EQ(r.exit_code, 0) << c.where << ":\n" << r.output << "\nthe script:\n" << test::read_bytes(script);
    // Every file named with -o: an image of at least one pixel.
    std::istringstream lines(r.output);
    int images = 0;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("doc-test-output: ", 0) != 0) continue;
        const std::string path = line.substr(17);
        ++images;
        try {
            const Image image = read_image(path, OutputEncoding::Linear);
            EXPECT_GT(image.width, 0) << path;
            EXPECT_GT(image.height, 0) << path;
        } catch (const std::exception& e) {
            ADD_FAILURE() << c.where << ": " << path << " is no image: " << e.what();
        }
    }
    std::printf("%s: %d output image%s checked\n", c.where.c_str(), images, images == 1 ? "" : "s");
}

INSTANTIATE_TEST_SUITE_P(Docs, DocsCommands, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// The marker machinery itself, on text of its own.
TEST(DocsCommandsMachinery, SplitsSmallersAndFindsOutputs) {
    const std::vector<Command> commands = split_commands(
        "# a comment\n"
        "senca render a.toml -o a.png   # trailing\n"
        "senca render b.toml --spp 256 \\\n  -o b.exr\n"
        "cat > t.txt <<'END'\nquit\nEND\n"
        "for n in 1 2; do\n  senca texture $n.toml -o $n.png\ndone\n"
        "for n in 1 2; do echo $n; done\n"
        "senca info --gl\n",
        10);
    ASSERT_EQ(commands.size(), 6u);
    EXPECT_EQ(commands[4].text, "for n in 1 2; do echo $n; done\n");
    EXPECT_EQ(commands[5].line, 22);
    EXPECT_EQ(commands[0].line, 12);
    EXPECT_EQ(commands[1].text, "senca render b.toml --spp 256 \\\n  -o b.exr\n");
    EXPECT_EQ(commands[2].text, "cat > t.txt <<'END'\nquit\nEND\n");
    EXPECT_EQ(commands[3].line, 18);
    EXPECT_EQ(made_smaller(commands[1].text, "--spp 4 --size 64x48"),
              "senca render --size 64x48 b.toml --spp 4 \\\n  -o b.exr\n");
    EXPECT_EQ(made_smaller("senca render x.toml --time 10 --size 512x512\n", "--time 1 --size 32x32"),
              "senca render x.toml --time 1 --size 32x32\n");
    EXPECT_EQ(outputs_of(commands[1].text), std::vector<std::string>{"b.exr"});
    EXPECT_EQ(outputs_of(commands[3].text), std::vector<std::string>{});
    EXPECT_TRUE(doc::is_whole_command("senca render scenes/demo.toml -o demo.png"));
    EXPECT_TRUE(doc::is_whole_command("senca info --gl"));
    EXPECT_FALSE(doc::is_whole_command("senca render INPUT -o OUT"));
    EXPECT_FALSE(doc::is_whole_command("senca compare --backends"));
    EXPECT_FALSE(doc::is_whole_command("senca render model.glb"));
    EXPECT_FALSE(doc::is_whole_command("senca merge PART.exr... -o OUT.exr"));
}

// The scripts fail where the text and the command disagree: a status other than the one the
// text gives, a failure inside a loop, a named output not written.
TEST(DocsCommandsMachinery, ScriptsFailWhereTheCommandsDoNotDoWhatTheTextSays) {
    const std::string root = test::scratch_dir();
    const auto run = [&](std::vector<Command> commands, int last_exit) {
        Case c;
        c.where = "doc.md:1";
        c.commands = std::move(commands);
        c.last_exit = last_exit;
        const std::string script = test::write_file(test::scratch_dir(), "case.sh", script_of(c, root));
        return test::run_command("bash " + shell_quote(script));
    };
    const Command missing{3, "senca render missing.toml -o x.png\n"};
    test::CommandResult r = run({missing}, 2);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    r = run({missing}, 0);
    EXPECT_EQ(r.exit_code, 100) << r.output;
    EXPECT_NE(r.output.find("doc-test: doc.md:3: senca render missing.toml -o x.png exited with status 2, expected 0"),
              std::string::npos)
        << r.output;
    r = run({{5, "for n in a b; do\n  false\n  true\ndone\n"}}, 0);
    EXPECT_EQ(r.exit_code, 100) << r.output;
    EXPECT_NE(r.output.find(": inside it, false (exit status 1)"), std::string::npos) << r.output;
    r = run({{7, "true -o y.png\n"}}, 0);
    EXPECT_EQ(r.exit_code, 100) << r.output;
    EXPECT_NE(r.output.find("wrote no y.png"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace senca
