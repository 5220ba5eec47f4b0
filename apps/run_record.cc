#include "run_record.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

namespace Apps
{
  namespace fs = std::filesystem;

  /** A stream buffer that writes to two: the terminal's and the log's. */
  class RunLog::Tee : public std::streambuf
  {
  public:
    Tee(std::streambuf *a, std::streambuf *b)
      : a_(a)
      , b_(b)
    {}

  protected:
    int
    overflow(const int c) override
    {
      if (c == traits_type::eof())
        return traits_type::not_eof(c);
      const char ch = traits_type::to_char_type(c);
      const int  ra = a_ ? a_->sputc(ch) : c;
      const int  rb = b_->sputc(ch);
      return ra == traits_type::eof() || rb == traits_type::eof() ? traits_type::eof() : c;
    }
    std::streamsize
    xsputn(const char *s, const std::streamsize n) override
    {
      const std::streamsize na = a_ ? a_->sputn(s, n) : n;
      const std::streamsize nb = b_->sputn(s, n);
      return std::min(na, nb);
    }
    int
    sync() override
    {
      const int ra = a_ ? a_->pubsync() : 0;
      const int rb = b_->pubsync();
      return ra == 0 && rb == 0 ? 0 : -1;
    }

  private:
    std::streambuf *a_, *b_;
  };

  RunLog::RunLog(const std::string &file, const std::string &command, const bool append)
    : file_(std::make_unique<std::ofstream>(file, append ? std::ios::app : std::ios::trunc))
  {
    AssertThrow(file_->good(), dealii::ExcMessage("Cannot write the run log '" + file +
                                                  "'; check that the output directory is writable."));
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    char              date[64];
    std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    *file_ << (append ? "\n" : "") << "# " << command << "   (" << date << ")" << std::endl;
    old_out_ = std::cout.rdbuf();
    old_err_ = std::cerr.rdbuf();
    out_     = std::make_unique<Tee>(old_out_, file_->rdbuf());
    err_     = std::make_unique<Tee>(old_err_, file_->rdbuf());
    std::cout.rdbuf(out_.get());
    std::cerr.rdbuf(err_.get());
  }

  RunLog::~RunLog()
  {
    std::cout.flush();
    std::cerr.flush();
    std::cout.rdbuf(old_out_);
    std::cerr.rdbuf(old_err_);
  }

  namespace
  {
    /** The files named by `include F` lines of @p text (deal.II: "include" or "INCLUDE"). */
    std::vector<std::string>
    included_files(const std::string &text)
    {
      static const std::regex  line(R"(^\s*(include|INCLUDE)\s+(\S.*?)\s*$)");
      std::vector<std::string> out;
      std::istringstream       in(text);
      std::string              l;
      while (std::getline(in, l))
        {
          std::smatch m;
          const std::string code = l.substr(0, l.find('#'));
          if (std::regex_match(code, m, line))
            out.push_back(m[2]);
        }
      return out;
    }

    std::string
    read_text(const std::string &file)
    {
      std::ifstream in(file, std::ios::binary);
      AssertThrow(in.good(), dealii::ExcMessage("Cannot read the parameter file '" + file + "'."));
      std::ostringstream s;
      s << in.rdbuf();
      return s.str();
    }

    void
    write_text(const std::string &file, const std::string &text)
    {
      std::ofstream out(file, std::ios::binary);
      out << text;
      AssertThrow(out.good(), dealii::ExcMessage("Cannot write '" + file + "'; check the output directory."));
    }
  } // namespace

  std::vector<std::string>
  copy_original_parameters(const std::string &prm_file, const std::string &dir)
  {
    write_text(dir + "/original.prm", read_text(prm_file));
    std::vector<std::string> copied;
    std::set<std::string>    seen;
    std::vector<std::string> todo = included_files(read_text(prm_file));
    while (!todo.empty())
      {
        const std::string f = todo.back();
        todo.pop_back();
        if (!seen.insert(fs::weakly_canonical(f).string()).second)
          continue;
        const std::string text = read_text(f);
        write_text(dir + "/" + fs::path(f).filename().string(), text);
        copied.push_back(f);
        for (const auto &g : included_files(text))
          todo.push_back(g);
      }
    return copied;
  }

  ParameterFormat
  parameter_format(const std::string &text)
  {
    if (text == "text")
      return ParameterFormat::text;
    if (text == "json")
      return ParameterFormat::json;
    if (text == "markdown")
      return ParameterFormat::markdown;
    AssertThrow(false, dealii::ExcMessage("--print-parameters " + text + ": expected text, json or markdown."));
    return ParameterFormat::text;
  }

  namespace
  {
    /** Markdown table cell: no line breaks, | escaped. */
    std::string
    cell(std::string s)
    {
      for (char &c : s)
        if (c == '\n' || c == '\r')
          c = ' ';
      std::string out;
      for (const char c : s)
        out += c == '|' ? std::string("\\|") : std::string(1, c);
      return out;
    }

    /** One section of deal.II's JSON tree as markdown: its entries as a table, then its
     *  subsections under deeper headings. Entries are objects with "value"; sections not. */
    void
    markdown_section(const nlohmann::ordered_json &node, const std::string &path, const int depth, std::ostream &out)
    {
      std::vector<std::pair<std::string, const nlohmann::ordered_json *>> entries, sections;
      for (const auto &[key, value] : node.items())
        if (value.is_object())
          (value.contains("value") ? entries : sections).emplace_back(key, &value);
      if (!entries.empty())
        {
          out << "\n" << std::string(std::min(depth, 6), '#') << " " << (path.empty() ? "(top level)" : path)
              << "\n\n| entry | default | allowed | documentation |\n|---|---|---|---|\n";
          for (const auto &[key, e] : entries)
            out << "| " << cell(key) << " | `" << cell(e->value("default_value", "")) << "` | "
                << cell(e->value("pattern_description", "")) << " | " << cell(e->value("documentation", ""))
                << " |\n";
        }
      for (const auto &[key, s] : sections)
        markdown_section(*s, path.empty() ? key : path + "/" + key, depth + 1, out);
    }

    /** deal.II writes section and entry names mangled in JSON (spaces as %20 and so on). */
    std::string
    demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(s[i + 1]) && std::isxdigit(s[i + 2]))
          {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    nlohmann::ordered_json
    demangled(const nlohmann::ordered_json &node)
    {
      if (!node.is_object())
        return node;
      nlohmann::ordered_json out = nlohmann::ordered_json::object();
      for (const auto &[key, value] : node.items())
        out[demangle(key)] = demangled(value);
      return out;
    }
  } // namespace

  void
  print_parameters(const dealii::ParameterHandler &prm, const ParameterFormat format, std::ostream &out)
  {
    using PH = dealii::ParameterHandler;
    if (format == ParameterFormat::text)
      {
        prm.print_parameters(out, PH::OutputStyle(PH::Description | PH::KeepDeclarationOrder));
        return;
      }
    std::ostringstream json;
    prm.print_parameters(json, PH::OutputStyle(PH::JSON | PH::KeepDeclarationOrder));
    const nlohmann::ordered_json tree = demangled(nlohmann::ordered_json::parse(json.str()));
    if (format == ParameterFormat::json)
      {
        out << tree.dump(2) << "\n";
        return;
      }
    out << "# Carneiro parameters\n\nEvery entry of a scene file (`set Entry = value` inside "
           "`subsection Section ... end`), its default, the values it accepts and what it does.\n";
    markdown_section(tree, "", 2, out);
  }

  std::string
  shell_quote(const std::string &s)
  {
    std::string out = "'";
    for (const char c : s)
      out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  }

  std::string
  script_path(const std::string &name)
  {
    std::error_code ec;
    const fs::path  exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
      {
        const fs::path installed = exe.parent_path().parent_path() / "share" / "carneiro" / name;
        if (fs::exists(installed))
          return installed.string();
      }
    return std::string(CARNEIRO_SOURCE_DIR) + "/apps/" + name;
  }

  int
  run_and_print(const std::string &command)
  {
    std::cout.flush();
    FILE *pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe)
      return -1;
    std::array<char, 4096> buffer;
    std::size_t            n;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
      std::cout.write(buffer.data(), static_cast<std::streamsize>(n));
    std::cout.flush();
    return pclose(pipe);
  }
} // namespace Apps
