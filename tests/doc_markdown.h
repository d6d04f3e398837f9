// The documents' fenced blocks, inline commands and doc-test markers, for the tests that run
// and load what README.md and docs/*.md show (docs_commands_test.cpp, docs_examples_test.cpp).
//
// A marker is an HTML comment of one line, invisible where the Markdown is rendered:
//
//   <!-- doc-test: VERB ARGUMENTS -->            the next fenced block of the document
//   <!-- doc-test: VERB "PREFIX" ARGUMENTS -->   every command of the document (in a block or
//                                                inline) that starts with PREFIX
//
// The verbs:
//   skip REASON        not run (or, for a ```toml block, not loaded); the reason is printed
//   smaller OPTIONS    in each senca command, each option of OPTIONS replaces the value the
//                      command gives it (`--spp 256` -> `--spp 4`); --size is also added to
//                      a `senca render` or `senca compare` that has none
//   exit N             the block's last command must exit with status N (others: 0)
//   save PATH          the ```toml block is written to PATH in the test's copy of the tree,
//                      before any command runs (a file the text says to save)
//   material [DIR]     the ```toml block is the keys of one [[material]], loaded inside one
//                      of a scene saved in DIR (default scenes/, as every other block)
//   add-to SCENE       the ```toml block is loaded added to the end of the scene file SCENE
//                      (its keys need the scene's lights or objects)
//   node DIR           the ```toml block is a texture node file, saved in DIR; a first line
//                      "# PATH" says it is the file PATH, whose keys it must then show as they are
//
// The pictures the documents show (docs/images/..., tests/docs_images_test.cpp renders them
// again and compares; scripts/make-doc-images.sh makes them):
//   image PATH         the picture PATH (from the repository's root) is what the document's one
//                      command writing PATH with -o makes (a command in a ```sh block or an
//                      inline one, usually the picture's caption; with --passes, OUT-ambient ...)
//   image "PREFIX" PATH   ... what the document's one command (or inline code span) starting
//                      with PREFIX makes, its -o file renamed PATH (a command the text teaches)
//   images DIR         the next ```sh block, run from the root, makes every picture in DIR
//                      that the documents show
//   image PATH skip REASON   not made by a command of the documents; the reason is printed
//   ... needs FILE     (after PATH) made only where FILE exists, else skipped, saying so
#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace senca::doc {

struct Marker {
    int line = 0;
    std::string verb;
    std::string prefix;     // empty: the marker is the next block's
    std::string arguments;  // the rest of the comment
};

struct Block {
    std::string file;  // relative to the source folder: "README.md", "docs/textures.md"
    int line = 0;      // of the opening fence
    std::string language;
    std::string text;
    std::vector<Marker> markers;  // those written before it, since the block before
};

struct InlineCommand {
    std::string file;
    int line = 0;
    std::string text;  // line breaks inside the code span as spaces
};

// A picture the document shows, ![alt](PATH): PATH from the repository's root.
struct Picture {
    int line = 0;
    std::string path;
};

struct Document {
    std::string file;
    std::vector<Block> blocks;
    std::vector<InlineCommand> commands;  // inline `senca ...` spans that are whole commands
    std::vector<InlineCommand> spans;     // every inline code span
    std::vector<Marker> prefixed;         // the markers with a "PREFIX"
    std::vector<Marker> markers;          // every marker, in the document's order
    std::vector<Picture> pictures;        // in the document's order
};

// README.md and docs/*.md of the source folder, in that order (docs/ by name).
std::vector<Document> read_documents(const std::string& source_dir);

// The markers of `verb` that apply to a block's or inline command `text` (prefixed ones whose
// prefix starts the command), block markers first.
std::vector<Marker> markers_for(const Document& document, const std::vector<Marker>& own, const std::string& verb,
                                const std::string& text);

// A command of a shell block: a line with its continuations, a here-document, a loop's body.
struct Command {
    int line = 0;
    std::string text;
};

// A block's commands: a line with its continuations (a trailing backslash), here-documents and
// for/while/if bodies; comment lines and blank lines are no commands.
std::vector<Command> split_commands(const std::string& text, int first_line);

// The literal -o names of a command (not those with a shell variable or a frame pattern).
std::vector<std::string> outputs_of(const std::string& command);

// A `smaller OPTIONS` marker applied to a command.
std::string made_smaller(std::string command, const std::string& options);

// ---- implementation (header-only: each test program includes it once) ----

inline std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// A word that stands for something: "SCENE", "OUT", "WxH", "PART.exr...", "[fFFFF-]", "$i".
inline bool is_placeholder(const std::string& word) {
    if (word.empty()) return false;
    if (std::isupper(static_cast<unsigned char>(word[0]))) return true;
    return word.find("...") != std::string::npos || word.find_first_of("[|$<>") != std::string::npos;
}

// An inline `senca ...` span that is a whole command, not a mention of one or its syntax: a
// command name, no placeholder, an output (-o) for the commands that write one, an argument
// for info and view.
inline bool is_whole_command(const std::string& span) {
    std::istringstream in(span);
    std::vector<std::string> words{std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
    if (words.size() < 3 || words[0] != "senca") return false;
    static const std::vector<std::string> writers = {"render", "compare", "merge", "texture", "submit"};
    const bool writes = std::find(writers.begin(), writers.end(), words[1]) != writers.end();
    if (!writes && words[1] != "info" && words[1] != "view") return false;
    for (const std::string& w : words)
        if (is_placeholder(w)) return false;
    return !writes || std::find(words.begin(), words.end(), "-o") != words.end();
}

inline Marker parse_marker(const std::string& body, int line) {
    Marker m;
    m.line = line;
    std::string rest = trim(body);
    const size_t space = rest.find(' ');
    m.verb = rest.substr(0, space);
    rest = space == std::string::npos ? "" : trim(rest.substr(space));
    if (!rest.empty() && rest[0] == '"') {
        const size_t close = rest.find('"', 1);
        m.prefix = rest.substr(1, close - 1);
        rest = close == std::string::npos ? "" : trim(rest.substr(close + 1));
    }
    if (!rest.empty() && rest[0] == ':') rest = trim(rest.substr(1));
    m.arguments = rest;
    return m;
}

inline Document read_document(const std::string& source_dir, const std::string& file) {
    Document doc;
    doc.file = file;
    std::ifstream in(source_dir + "/" + file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    static const std::regex marker(R"(^\s*<!-- doc-test: (.*) -->\s*$)");
    std::vector<Marker> pending;
    std::string prose;           // the text outside the blocks, blocks as empty lines
    std::vector<int> prose_line;  // the document's line of each character of prose
    for (size_t i = 0; i < lines.size(); ++i) {
        const std::string t = trim(lines[i]);
        std::smatch m;
        if (std::regex_match(lines[i], m, marker)) {
            Marker k = parse_marker(m[1], int(i) + 1);
            (k.prefix.empty() ? pending : doc.prefixed).push_back(k);
            doc.markers.push_back(k);
            continue;
        }
        if (t.rfind("```", 0) == 0) {
            Block b;
            b.file = file;
            b.line = int(i) + 1;
            b.language = trim(t.substr(3));
            b.markers = pending;
            pending.clear();
            const size_t indent = lines[i].find('`');
            for (++i; i < lines.size() && trim(lines[i]).rfind("```", 0) != 0; ++i)
                b.text += (lines[i].size() >= indent && trim(lines[i].substr(0, indent)).empty() ? lines[i].substr(indent)
                                                                                                    : lines[i]) +
                          "\n";
            doc.blocks.push_back(b);
            prose += "\n";
            prose_line.push_back(int(i) + 1);
            continue;
        }
        prose += lines[i] + "\n";
        for (size_t c = 0; c <= lines[i].size(); ++c) prose_line.push_back(int(i) + 1);
        static const std::regex picture(R"(!\[[^\]]*\]\(([^)\s]+)\))");
        for (auto it = std::sregex_iterator(lines[i].begin(), lines[i].end(), picture); it != std::sregex_iterator(); ++it) {
            const std::filesystem::path path = (std::filesystem::path(file).parent_path() / std::string((*it)[1])).lexically_normal();
            doc.pictures.push_back({int(i) + 1, path.generic_string()});
        }
    }
    // Inline code spans (single backticks; a span may run over a line break).
    for (size_t at = 0; (at = prose.find('`', at)) != std::string::npos;) {
        if (prose.compare(at, 2, "``") == 0) {
            at = prose.find_first_not_of('`', at);
            continue;
        }
        const size_t close = prose.find('`', at + 1);
        if (close == std::string::npos) break;
        std::string span = prose.substr(at + 1, close - at - 1);
        if (span.find("\n\n") == std::string::npos) {
            std::replace(span.begin(), span.end(), '\n', ' ');
            span = std::regex_replace(span, std::regex(" +"), " ");
            doc.spans.push_back({file, prose_line[at], trim(span)});
            if (is_whole_command(trim(span))) doc.commands.push_back({file, prose_line[at], trim(span)});
        }
        at = close + 1;
    }
    return doc;
}

inline std::vector<Document> read_documents(const std::string& source_dir) {
    std::vector<Document> docs;
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(source_dir + "/docs"))
        if (entry.path().extension() == ".md") files.push_back("docs/" + entry.path().filename().string());
    std::sort(files.begin(), files.end());
    files.insert(files.begin(), "README.md");
    for (const std::string& file : files) docs.push_back(read_document(source_dir, file));
    return docs;
}

inline std::vector<Marker> markers_for(const Document& document, const std::vector<Marker>& own, const std::string& verb,
                                       const std::string& text) {
    std::vector<Marker> found;
    for (const Marker& m : own)
        if (m.verb == verb) found.push_back(m);
    for (const Marker& m : document.prefixed)
        if (m.verb == verb && text.rfind(m.prefix, 0) == 0) found.push_back(m);
    return found;
}

// A block's commands: a line with its continuations (a trailing backslash), here-documents and
// for/while/if bodies; comment lines and blank lines are no commands.
inline std::vector<Command> split_commands(const std::string& text, int first_line) {
    std::vector<Command> commands;
    std::istringstream in(text);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    static const std::regex heredoc(R"(<<-?\s*['"]?(\w+)['"]?)");
    static const std::regex opens(R"(^(for|while|until|if)\b)"), closes(R"((^|;\s*)(done|fi)\b)");
    for (size_t i = 0; i < lines.size(); ++i) {
        const std::string t = trim(lines[i]);
        if (t.empty() || t[0] == '#') continue;
        Command c{first_line + 1 + int(i), ""};
        int depth = 0;
        while (true) {
            const std::string l = lines[i], lt = trim(l);
            c.text += l + "\n";
            std::smatch m;
            if (std::regex_search(l, m, heredoc)) {
                const std::string end = m[1];
                while (++i < lines.size() && trim(lines[i]) != end) c.text += lines[i] + "\n";
                if (i < lines.size()) c.text += lines[i] + "\n";
            }
            if (std::regex_search(lt, opens)) ++depth;
            if (std::regex_search(lt, closes)) --depth;
            const bool continued = !lt.empty() && lt.back() == '\\';
            if ((!continued && depth <= 0) || i + 1 >= lines.size()) break;
            ++i;
        }
        commands.push_back(c);
    }
    return commands;
}

// The literal -o names of a command (not those with a shell variable or a frame pattern).
inline std::vector<std::string> outputs_of(const std::string& command) {
    std::vector<std::string> outputs;
    static const std::regex output(R"((?:^|\s)(?:-o|--output)(?:\s+|=)([^\s;|&]+))");
    for (auto it = std::sregex_iterator(command.begin(), command.end(), output); it != std::sregex_iterator(); ++it) {
        const std::string name = (*it)[1];
        if (name.find_first_of("$%") == std::string::npos) outputs.push_back(name);
    }
    return outputs;
}

// `smaller OPTIONS`: each option's value replaced where the command gives one; --size added
// to a senca render or compare without one (after the command's name).
inline std::string made_smaller(std::string command, const std::string& options) {
    std::istringstream in(options);
    std::vector<std::string> words{std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
    for (size_t i = 0; i + 1 < words.size(); i += 2) {
        const std::string& option = words[i];
        const std::string& value = words[i + 1];
        const std::regex given("(^|\\s)" + option + "(\\s+|=)\\S+");
        if (std::regex_search(command, given)) {
            command = std::regex_replace(command, given, "$1" + option + " " + value);
        } else if (option == "--size") {
            command = std::regex_replace(command, std::regex(R"((^|\s)(senca (render|compare)) )"),
                                         "$1$2 --size " + value + " ");
        }
    }
    return command;
}

// A copy of the tree for the documents' commands and files: scenes/ and docs/ copied (they
// write beside them), build/ the build folder, and the blocks marked `save PATH` saved there.
inline std::string copy_of_tree() {
    namespace fs = std::filesystem;
    const std::string root = test::scratch_dir();
    const fs::path source = test::source_dir();
    fs::copy(source / "scenes", fs::path(root) / "scenes", fs::copy_options::recursive);
    fs::copy(source / "docs", fs::path(root) / "docs", fs::copy_options::recursive);
    fs::create_directories(fs::path(root) / "bench");
    fs::copy(source / "bench" / "scenes", fs::path(root) / "bench" / "scenes", fs::copy_options::recursive);
    fs::create_directory_symlink(fs::path(SENCA_EXECUTABLE).parent_path(), fs::path(root) / "build");
    for (const Document& d : read_documents(test::source_dir()))
        for (const Block& b : d.blocks)
            for (const Marker& m : b.markers)
                if (m.verb == "save")
                    test::write_file((fs::path(root) / m.arguments).parent_path().string(),
                                     fs::path(m.arguments).filename().string(), b.text);
    return root;
}

}  // namespace senca::doc
