#include "image/golden_report.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <filesystem>

#include "common/atomic_file.h"

namespace ps1x {

namespace {

namespace fs = std::filesystem;

std::string Escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// A relative URL: path segments percent-encoded where HTML attributes or URLs need it.
std::string Href(const std::string& path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

std::string Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", v);
}

constexpr const char* kStyle =
    R"(body{font-family:sans-serif;margin:1em;background:#fafafa;color:#222}
table{border-collapse:collapse;margin-bottom:1em}td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top}
th{background:#eee;text-align:left}.pass{color:#176f2c}.warn{color:#9a6700}.fail{color:#b00020}
.verdict{font-weight:bold;text-transform:uppercase}figure{display:inline-block;margin:0 8px 8px 0}
figcaption{font-size:small;color:#555}img{image-rendering:pixelated;min-width:128px;max-width:384px;border:1px solid #999}
.nums td{border:none;padding:1px 6px;font-family:monospace}h2{margin-top:1.5em})";

std::string Figure(const std::string& caption, const std::string& link) {
  if (link.empty()) return {};
  return fmt::format(
      "<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a>"
      "<figcaption>{1}</figcaption></figure>",
      Href(link), Escape(caption));
}

std::string NumbersTable(const ReportCase& c) {
  const CompareResult& r = c.result;
  std::string rows;
  auto row = [&rows](const std::string& k, const std::string& v) {
    rows += fmt::format("<tr><td>{}</td><td>{}</td></tr>", Escape(k), Escape(v));
  };
  row("size", fmt::format("{}x{}, {} channel(s)", r.width, r.height, r.channels));
  if (!r.structural_mismatch) {
    row("max error", r.max_x >= 0 ? fmt::format("{} at ({}, {}) channel {}: expected {}, actual {}",
                                                Num(r.max_error), r.max_x, r.max_y, r.max_channel,
                                                Num(r.expected_at_max), Num(r.actual_at_max))
                                  : "0");
    row("mean / RMS error", Num(r.mean_error) + " / " + Num(r.rms_error));
    row("PSNR", Num(r.psnr) + " dB");
    row("pixels over fail", fmt::format("{} of {}", r.pixels_over_fail, r.pixels));
    row("pixels over warn", fmt::format("{} of {}", r.pixels_over_warn, r.pixels));
    row("NaN/Inf mismatches", fmt::format("{}", r.nonfinite_mismatches));
  }
  const CompareThresholds& t = c.thresholds;
  row("thresholds",
      fmt::format("fail {}, failpercent {}%, hardfail {}, warn {}, warnpercent {}%", Num(t.fail),
                  Num(t.failpercent), Num(t.hardfail), Num(t.warn), Num(t.warnpercent)));
  if (!c.tolerance_reason.empty()) row("tolerance reason", c.tolerance_reason);
  if (!c.variant.empty()) row("reference variant", c.variant);
  return "<table class=\"nums\">" + rows + "</table>";
}

std::string MakeRelative(const std::string& link, const fs::path& page_dir) {
  if (link.empty() || !fs::path(link).is_absolute()) return link;
  std::error_code ec;
  fs::path rel = fs::relative(fs::path(link), page_dir, ec);
  return ec || rel.empty() ? link : rel.generic_string();
}

}  // namespace

std::string RenderGoldenReportHtml(const ReportInfo& info, const std::vector<ReportCase>& cases) {
  int counts[3] = {0, 0, 0};
  for (const ReportCase& c : cases) ++counts[static_cast<int>(c.result.verdict)];
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">";
  html +=
      fmt::format("<title>{}</title><style>{}</style></head><body>\n", Escape(info.title), kStyle);
  html += fmt::format("<h1>{}</h1>\n", Escape(info.title));
  html += fmt::format(
      "<p><span class=\"pass\">{} pass</span>, <span class=\"warn\">{} warn</span>, "
      "<span class=\"fail\">{} fail</span> of {} case(s)</p>\n",
      counts[0], counts[1], counts[2], cases.size());
  if (!info.properties.empty()) {
    html += "<table>";
    for (const auto& [k, v] : info.properties) {
      html += fmt::format("<tr><th>{}</th><td>{}</td></tr>", Escape(k), Escape(v));
    }
    html += "</table>\n";
  }
  // Summary first, so failures are found without scrolling; each name links to its section.
  html +=
      "<table><tr><th>case</th><th>verdict</th><th>max error</th><th>pixels over fail</th>"
      "</tr>\n";
  for (size_t i = 0; i < cases.size(); ++i) {
    const CompareResult& r = cases[i].result;
    const std::string v(VerdictName(r.verdict));
    html += fmt::format(
        "<tr><td><a href=\"#case{}\">{}</a></td><td class=\"verdict {}\">{}</td>"
        "<td>{}</td><td>{}</td></tr>\n",
        i, Escape(cases[i].name), v, v, r.structural_mismatch ? "-" : Num(r.max_error),
        r.structural_mismatch ? std::string("-") : fmt::format("{}", r.pixels_over_fail));
  }
  html += "</table>\n";
  for (size_t i = 0; i < cases.size(); ++i) {
    const ReportCase& c = cases[i];
    const std::string v(VerdictName(c.result.verdict));
    html += fmt::format("<h2 id=\"case{}\">{} <span class=\"verdict {}\">{}</span></h2>\n", i,
                        Escape(c.name), v, v);
    if (!c.result.reasons.empty() || !c.notes.empty()) {
      html += "<ul>";
      for (const std::string& reason : c.result.reasons) {
        html += "<li>" + Escape(reason) + "</li>";
      }
      for (const std::string& note : c.notes) html += "<li>" + Escape(note) + "</li>";
      html += "</ul>\n";
    }
    html += "<div>" + Figure("expected", c.expected_image) + Figure("actual", c.actual_image) +
            Figure("difference (scaled to max)", c.diff_image) +
            Figure("heatmap", c.heatmap_image) + "</div>\n";
    html += NumbersTable(c) + "\n";
  }
  html += "</body></html>\n";
  return html;
}

std::string WriteGoldenReport(const std::string& path, const ReportInfo& info,
                              std::vector<ReportCase> cases) {
  fs::path page_dir = fs::absolute(fs::path(path)).parent_path();
  for (ReportCase& c : cases) {
    for (std::string* link :
         {&c.expected_image, &c.actual_image, &c.diff_image, &c.heatmap_image}) {
      *link = MakeRelative(*link, page_dir);
    }
  }
  return WriteFileAtomic(path, RenderGoldenReportHtml(info, cases));
}

}  // namespace ps1x
