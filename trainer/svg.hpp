#pragma once
// The one SVG writer of the project's pictures (figures.cpp, toy.cpp): a document of shapes and escaped
// text, and a line chart that lays itself out: ticks on round values (1, 2 or 5 x 10^k), a legend in a
// column of its own sized to its longest label (never over the data, never cut off), notes below.
// Text widths are estimated (0.6 em a character of a sans-serif face), which is generous for the
// labels used here.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tdgr::svg {

struct TextStyle {
  double size = 12;
  const char* anchor = "start";  // start | middle | end
  std::string fill = "#222";
  bool bold = false;
};

class Document {
 public:
  Document(double width, double height);
  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& stroke = "none");
  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1,
            const std::string& dash = "");
  void polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke, double width,
                const std::string& dash = "", double opacity = 1);
  void circle(double cx, double cy, double r, const std::string& fill, const std::string& stroke = "none",
              double stroke_width = 1, const std::string& dash = "", double opacity = 1);
  void text(double x, double y, const std::string& text, const TextStyle& style = {});
  // The finished document.
  std::string str() const;

 private:
  double width_, height_;
  std::string body_;
};

// The estimated width of text at a font size.
double text_width(const std::string& text, double size);
// Round tick values (steps of 1, 2 or 5 x 10^k), about `target` of them, covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 5);
// A tick value with as many decimals as its step needs (0.004107 never appears for a step of 0.001).
std::string tick_label(double value, double step);
// Ten distinguishable colours; series past ten reuse them dashed (line_dash).
const char* colour(int i);
const char* line_dash(int i);

struct Series {
  std::string label;
  std::vector<std::pair<double, double>> points;  // in order along x
  std::string colour = "#1f77b4";
  std::string dash;  // "" solid
  bool markers = true;
};

struct LineChart {
  std::string title;
  std::string x_label, y_label;
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>>
      x_ticks;                         // explicit ticks (e.g. stage numbers); empty: round values
  std::optional<double> y_min, y_max;  // fixed range (e.g. 0 .. 100 %); else from the data
  std::vector<std::string> notes;      // lines under the chart
};

// The chart as SVG text, plot_width x plot_height for the data area.
std::string render(const LineChart& chart, double plot_width = 540, double plot_height = 300);

}  // namespace tdgr::svg
