#include "minor/fixed_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace minor {

namespace {

// No map of a building needs more cells than this; a header claiming more is corrupt.
constexpr long long kMaxPixels = 400LL * 1000 * 1000;

bool fail(std::string* error, const std::string& what) {
  if (error)
    *error = what;
  return false;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos)
    return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::string unquote(const std::string& s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

bool parseNumber(const std::string& s, double* out) {
  const std::string t = trim(s);
  if (t.empty())
    return false;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v))
    return false;
  *out = v;
  return true;
}

// Reads the next header token of a PGM, skipping white space and # comments.
bool pgmToken(std::istream& f, std::string* token) {
  token->clear();
  int c;
  while ((c = f.get()) != EOF) {
    if (c == '#') {
      while ((c = f.get()) != EOF && c != '\n') {
      }
      continue;
    }
    if (!std::isspace(c))
      break;
  }
  while (c != EOF && !std::isspace(c)) {
    token->push_back(static_cast<char>(c));
    c = f.get();
  }
  return !token->empty();
}

bool pgmInt(std::istream& f, long long* out) {
  std::string t;
  if (!pgmToken(f, &t))
    return false;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (end != t.c_str() + t.size())
    return false;
  *out = v;
  return true;
}

}  // namespace

bool parseMapServerYaml(const std::string& text, MapServerYaml* yaml, std::string* error) {
  MapServerYaml y;
  bool have_image = false, have_resolution = false, have_origin = false;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos && line.find_first_of("\"'") > hash)
      line = line.substr(0, hash);  // a comment (a # inside a quoted name is kept)
    line = trim(line);
    if (line.empty())
      continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos)
      return fail(error, "line " + std::to_string(number) + " is not 'key: value': " + line);
    const std::string key = trim(line.substr(0, colon));
    const std::string value = trim(line.substr(colon + 1));
    auto bad = [&](const std::string& what) {
      return fail(error,
                  "'" + key + "' " + what + " (line " + std::to_string(number) + ": " + line + ")");
    };
    if (key == "image") {
      y.image = unquote(value);
      if (y.image.empty())
        return bad("is empty");
      have_image = true;
    } else if (key == "resolution") {
      if (!parseNumber(value, &y.resolution) || y.resolution <= 0.0)
        return bad("must be a positive number of metres per pixel");
      have_resolution = true;
    } else if (key == "origin") {
      if (value.size() < 2 || value.front() != '[' || value.back() != ']')
        return bad("must be [x, y, yaw]");
      std::vector<double> v;
      std::stringstream items(value.substr(1, value.size() - 2));
      std::string item;
      while (std::getline(items, item, ',')) {
        double d;
        if (!parseNumber(item, &d))
          return bad("must be [x, y, yaw] of numbers");
        v.push_back(d);
      }
      if (v.size() != 3)
        return bad("must have three numbers, [x, y, yaw]");
      y.origin_x = v[0];
      y.origin_y = v[1];
      y.origin_yaw = v[2];
      have_origin = true;
    } else if (key == "negate") {
      double d;
      if (value == "true" || value == "True")
        y.negate = true;
      else if (value == "false" || value == "False")
        y.negate = false;
      else if (parseNumber(value, &d) && (d == 0.0 || d == 1.0))
        y.negate = d != 0.0;
      else
        return bad("must be 0 or 1");
    } else if (key == "occupied_thresh") {
      if (!parseNumber(value, &y.occupied_thresh) || y.occupied_thresh < 0.0 ||
          y.occupied_thresh > 1.0)
        return bad("must be a number in [0, 1]");
    } else if (key == "free_thresh") {
      if (!parseNumber(value, &y.free_thresh) || y.free_thresh < 0.0 || y.free_thresh > 1.0)
        return bad("must be a number in [0, 1]");
    } else if (key == "mode") {
      y.mode = unquote(value);
      if (y.mode != "trinary" && y.mode != "scale" && y.mode != "raw")
        return bad("must be trinary, scale or raw");
    }
    // Other keys (e.g. a viewer's own) are not map_server's business, nor ours.
  }
  if (!have_image)
    return fail(error, "no 'image' key");
  if (!have_resolution)
    return fail(error, "no 'resolution' key");
  if (!have_origin)
    return fail(error, "no 'origin' key");
  if (y.free_thresh >= y.occupied_thresh)
    return fail(error, "free_thresh must be below occupied_thresh");
  *yaml = y;
  return true;
}

bool loadPgm(const std::string& path, GreyImage* image, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    return fail(error, "cannot open " + path);
  std::string magic;
  if (!pgmToken(f, &magic) || (magic != "P5" && magic != "P2"))
    return fail(error, path + ": not a PGM image (P5 or P2 expected)");
  long long w, h, maxval;
  if (!pgmInt(f, &w) || !pgmInt(f, &h) || !pgmInt(f, &maxval))
    return fail(error, path + ": malformed PGM header");
  if (w <= 0 || h <= 0 || w * h > kMaxPixels)
    return fail(error,
                path + ": implausible image size " + std::to_string(w) + " x " + std::to_string(h));
  if (maxval <= 0 || maxval > 255)
    return fail(error, path + ": only 8-bit PGM is supported (maximum value " +
                           std::to_string(maxval) + ")");
  GreyImage img;
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.pixels.resize(static_cast<size_t>(w * h));
  if (magic == "P5") {
    // The header ends with exactly one white-space character, already read.
    f.read(reinterpret_cast<char*>(img.pixels.data()), static_cast<std::streamsize>(w * h));
    if (f.gcount() != w * h)
      return fail(error, path + ": truncated (" + std::to_string(f.gcount()) + " of " +
                             std::to_string(w * h) + " pixels)");
  } else {
    for (auto& p : img.pixels) {
      long long v;
      if (!pgmInt(f, &v) || v < 0 || v > maxval)
        return fail(error, path + ": truncated or malformed pixel data");
      p = static_cast<uint8_t>(v);
    }
  }
  if (maxval != 255)
    for (auto& p : img.pixels)
      p = static_cast<uint8_t>((p * 255 + maxval / 2) / maxval);
  *image = std::move(img);
  return true;
}

int pixelOccupancy(uint8_t pixel, const MapServerYaml& yaml) {
  if (yaml.mode == "raw")
    return pixel <= 100 ? pixel : -1;
  // map_server: darker is more occupied, unless negated.
  const double p = yaml.negate ? pixel / 255.0 : (255.0 - pixel) / 255.0;
  if (p > yaml.occupied_thresh)
    return 100;
  if (p < yaml.free_thresh)
    return 0;
  if (yaml.mode == "scale")
    return static_cast<int>(
        std::lround(99.0 * (p - yaml.free_thresh) / (yaml.occupied_thresh - yaml.free_thresh)));
  return -1;
}

DenseMap occupancyFromImage(const GreyImage& image, const MapServerYaml& yaml) {
  const double r = yaml.resolution;
  const double c = std::cos(yaml.origin_yaw), s = std::sin(yaml.origin_yaw);
  // The image's corners in the map frame bound the cells.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (double u : {0.0, image.width * r})
    for (double v : {0.0, image.height * r}) {
      const double x = yaml.origin_x + c * u - s * v, y = yaml.origin_y + s * u + c * v;
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  // Cells sit on multiples of the resolution, as mapping's do.
  const long cx0 = std::lround(std::floor(x0 / r + 1e-6)),
             cy0 = std::lround(std::floor(y0 / r + 1e-6));
  const long cx1 = std::lround(std::ceil(x1 / r - 1e-6)) - 1,
             cy1 = std::lround(std::ceil(y1 / r - 1e-6)) - 1;
  DenseMap m;
  m.resolution = r;
  m.width = static_cast<int>(std::max(1L, cx1 - cx0 + 1));
  m.height = static_cast<int>(std::max(1L, cy1 - cy0 + 1));
  m.origin_x = cx0 * r;
  m.origin_y = cy0 * r;
  const size_t n = static_cast<size_t>(m.width) * m.height;
  m.occupancy.assign(n, -1);
  m.raw.assign(n, kCellUnknown);
  m.observed.assign(n, 0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      // The cell's centre in the image's frame, in pixels from its lower-left corner.
      const double px = (cx0 + x + 0.5) * r - yaml.origin_x,
                   py = (cy0 + y + 0.5) * r - yaml.origin_y;
      const double u = (c * px + s * py) / r, v = (-s * px + c * py) / r;
      if (u < 0.0 || v < 0.0 || u >= image.width || v >= image.height)
        continue;
      const int col = static_cast<int>(u), row = image.height - 1 - static_cast<int>(v);
      const int occ =
          pixelOccupancy(image.pixels[static_cast<size_t>(row) * image.width + col], yaml);
      const size_t i = static_cast<size_t>(y) * m.width + x;
      m.occupancy[i] = static_cast<int8_t>(occ);
      if (occ >= 0) {
        m.observed[i] = 1;
        m.raw[i] = static_cast<uint16_t>(kCellFree - (static_cast<long>(kCellFree) * occ) / 100);
      }
    }
  return m;
}

OccupancyGrid gridFromOccupancy(const DenseMap& occ, double hole_width) {
  const double r = occ.resolution;
  OccupancyGrid g(r);
  const int cx0 = static_cast<int>(std::lround(occ.origin_x / r));
  const int cy0 = static_cast<int>(std::lround(occ.origin_y / r));
  g.reserve(cx0, cy0, cx0 + occ.width - 1, cy0 + occ.height - 1);
  for (int y = 0; y < occ.height; ++y)
    for (int x = 0; x < occ.width; ++x) {
      const int8_t o = occ.occupancy[static_cast<size_t>(y) * occ.width + x];
      if (o >= 0)
        *g.mutableCell(cx0 + x, cy0 + y) =
            static_cast<uint16_t>(kCellFree - (static_cast<long>(kCellFree) * o) / 100);
    }
  // TinySLAM's V: the value falls linearly to occupied at the wall, over half the
  // hole's width, so that the matcher has a slope to climb.
  const double half = std::max(0.5 * hole_width, r);
  const int k = static_cast<int>(std::ceil(half / r));
  for (int y = 0; y < occ.height; ++y)
    for (int x = 0; x < occ.width; ++x) {
      if (occ.occupancy[static_cast<size_t>(y) * occ.width + x] < 50)
        continue;
      for (int dy = -k; dy <= k; ++dy)
        for (int dx = -k; dx <= k; ++dx) {
          const double d = std::hypot(dx, dy) * r;
          if (d >= half)
            continue;
          const auto v = static_cast<uint16_t>(kCellFree * d / half);
          const int cx = cx0 + x + dx, cy = cy0 + y + dy;
          const bool seen = g.observed(cx, cy);
          uint16_t* cell = g.mutableCell(cx, cy);
          *cell = seen ? std::min(*cell, v) : v;
        }
    }
  int bx0, by0, bx1, by1;
  if (g.bounds(&bx0, &by0, &bx1, &by1))
    g.refreshCoarse(bx0, by0, bx1, by1);
  return g;
}

OccupancyGrid gridFromRaw(const DenseMap& raw) {
  const double r = raw.resolution;
  OccupancyGrid g(r);
  const int cx0 = static_cast<int>(std::lround(raw.origin_x / r));
  const int cy0 = static_cast<int>(std::lround(raw.origin_y / r));
  g.reserve(cx0, cy0, cx0 + raw.width - 1, cy0 + raw.height - 1);
  for (int y = 0; y < raw.height; ++y)
    for (int x = 0; x < raw.width; ++x) {
      const size_t i = static_cast<size_t>(y) * raw.width + x;
      if (raw.observed[i])
        *g.mutableCell(cx0 + x, cy0 + y) = raw.raw[i];
    }
  int bx0, by0, bx1, by1;
  if (g.bounds(&bx0, &by0, &bx1, &by1))
    g.refreshCoarse(bx0, by0, bx1, by1);
  return g;
}

bool loadFixedMap(const std::string& yaml_path, const FixedMapOptions& options, FixedMap* map,
                  std::string* error) {
  std::ifstream f(yaml_path);
  if (!f)
    return fail(error, "cannot open the map file " + yaml_path);
  std::stringstream text;
  text << f.rdbuf();
  MapServerYaml yaml;
  std::string why;
  if (!parseMapServerYaml(text.str(), &yaml, &why))
    return fail(error, yaml_path + ": " + why);
  const size_t slash = yaml_path.find_last_of('/');
  const std::string folder = slash == std::string::npos ? "" : yaml_path.substr(0, slash + 1);
  const std::string image_path =
      !yaml.image.empty() && yaml.image[0] == '/' ? yaml.image : folder + yaml.image;
  GreyImage image;
  if (!loadPgm(image_path, &image, &why))
    return fail(error, yaml_path + ": " + why);
  FixedMap out;
  out.occupancy = occupancyFromImage(image, yaml);

  std::string base = yaml_path;
  const size_t dot = base.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
    base = base.substr(0, dot);
  const std::string raw_path = base + ".minorgrid";
  if (options.prefer_minorgrid && std::ifstream(raw_path).good()) {
    // The header's size must agree with the file's before anything is allocated
    // for it: a corrupt header must not ask for gigabytes.
    std::ifstream raw_file(raw_path, std::ios::binary | std::ios::ate);
    const long long bytes = static_cast<long long>(raw_file.tellg());
    raw_file.seekg(10);
    int32_t wh[2] = {0, 0};
    raw_file.read(reinterpret_cast<char*>(wh), sizeof(wh));
    const long long cells = static_cast<long long>(wh[0]) * wh[1];
    if (!raw_file || wh[0] <= 0 || wh[1] <= 0 || cells > kMaxPixels ||
        bytes < 10 + static_cast<long long>(sizeof(wh)) + 24 + 3 * cells)
      return fail(error, raw_path + ": truncated or not a MINORGRID1 file (" +
                             std::to_string(bytes) + " bytes)");
    DenseMap raw;
    if (!loadRawGrid(raw_path, &raw, &why))
      return fail(error, why);
    if (std::abs(raw.resolution - yaml.resolution) > 1e-6 * yaml.resolution)
      return fail(error, raw_path + " has a resolution of " + std::to_string(raw.resolution) +
                             " m, " + yaml_path + " one of " + std::to_string(yaml.resolution) +
                             " m: they are not the same map");
    if (std::abs(yaml.origin_yaw) > 1e-9)
      return fail(error, raw_path + " lies beside a map with a rotated origin: not minor's save");
    out.grid = gridFromRaw(raw);
    out.source = "minorgrid";
  } else {
    out.grid = gridFromOccupancy(out.occupancy, options.hole_width);
    out.source = "pgm";
  }
  *map = std::move(out);
  return true;
}

}  // namespace minor
