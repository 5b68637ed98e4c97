#include "minor/map_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "minor/atomic_file.h"
#include "minor/crc32.h"

namespace minor {

DenseMap exportGrid(const OccupancyGrid& grid, int margin) {
  DenseMap m;
  m.resolution = grid.resolution();
  int x0, y0, x1, y1;
  if (!grid.bounds(&x0, &y0, &x1, &y1)) {
    m.width = m.height = 1;
    m.occupancy.assign(1, -1);
    m.raw.assign(1, kCellUnknown);
    m.observed.assign(1, 0);
    return m;
  }
  // Shrink the tile-aligned box to the cells actually observed.
  int ox0 = x1, oy0 = y1, ox1 = x0, oy1 = y0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (grid.observed(x, y)) {
        ox0 = std::min(ox0, x);
        oy0 = std::min(oy0, y);
        ox1 = std::max(ox1, x);
        oy1 = std::max(oy1, y);
      }
  if (ox0 > ox1) {
    ox0 = ox1 = x0;
    oy0 = oy1 = y0;
  }
  ox0 -= margin;
  oy0 -= margin;
  ox1 += margin;
  oy1 += margin;
  m.width = ox1 - ox0 + 1;
  m.height = oy1 - oy0 + 1;
  m.origin_x = ox0 * m.resolution;
  m.origin_y = oy0 * m.resolution;
  const size_t n = static_cast<size_t>(m.width) * m.height;
  m.occupancy.assign(n, -1);
  m.raw.assign(n, kCellUnknown);
  m.observed.assign(n, 0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const size_t i = static_cast<size_t>(y) * m.width + x;
      if (!grid.observed(x + ox0, y + oy0))
        continue;
      m.raw[i] = grid.value(x + ox0, y + oy0);
      m.observed[i] = 1;
      m.occupancy[i] = occupancyPercent(m.raw[i]);
    }
  return m;
}

namespace {

bool fail(std::string* error, const std::string& what) {
  if (error)
    *error = what;
  return false;
}

std::string baseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// --- a minimal PNG writer: zlib "stored" blocks need no compressor library ---
void put32(std::vector<uint8_t>* v, uint32_t x) {
  for (int s = 24; s >= 0; s -= 8)
    v->push_back(static_cast<uint8_t>(x >> s));
}

void chunk(std::ostream& f, const char* type, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> buf;
  put32(&buf, static_cast<uint32_t>(data.size()));
  buf.insert(buf.end(), type, type + 4);
  buf.insert(buf.end(), data.begin(), data.end());
  put32(&buf, crc32(buf.data() + 4, buf.size() - 4));
  f.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
}

// Streams a PNG whose rows come from `row(y, out)`: with stored deflate blocks
// every length is known in advance, so nothing but one row is ever held.
template <typename Row>
bool writeRgbPng(const std::string& path, int w, int h, Row&& row, std::string* error) {
  AtomicFile file(path);
  if (!file.ok())
    return fail(error, file.error());
  std::ostream& f = file.stream();
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  f.write(reinterpret_cast<const char*>(sig), 8);
  std::vector<uint8_t> ihdr;
  put32(&ihdr, static_cast<uint32_t>(w));
  put32(&ihdr, static_cast<uint32_t>(h));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8-bit RGB
  chunk(f, "IHDR", ihdr);

  const uint64_t raw_len = static_cast<uint64_t>(h) * (3 * static_cast<uint64_t>(w) + 1);
  const uint64_t blocks = std::max<uint64_t>(1, (raw_len + 65534) / 65535);
  const uint64_t z_len = 2 + raw_len + 5 * blocks + 4;
  if (z_len > 0x7FFFFFFFULL)
    return fail(error, path + ": map too large for one PNG chunk");
  std::vector<uint8_t> head;
  put32(&head, static_cast<uint32_t>(z_len));
  head.insert(head.end(), {'I', 'D', 'A', 'T'});
  f.write(reinterpret_cast<const char*>(head.data()), 8);
  uint32_t crc = crc32(head.data() + 4, 4);
  uint32_t a = 1, b = 0;
  auto emit = [&](const uint8_t* d, size_t n, bool data) {
    f.write(reinterpret_cast<const char*>(d), static_cast<std::streamsize>(n));
    crc = crc32(d, n, crc);
    if (data)
      for (size_t i = 0; i < n; ++i) {
        a = (a + d[i]) % 65521;
        b = (b + a) % 65521;
      }
  };
  const uint8_t zhead[2] = {0x78, 0x01};
  emit(zhead, 2, false);
  std::vector<uint8_t> line(3 * static_cast<size_t>(w) + 1);
  uint64_t written = 0, block_left = 0;
  for (int y = 0; y < h; ++y) {
    line[0] = 0;  // filter: none
    row(y, line.data() + 1);
    size_t pos = 0;
    while (pos < line.size()) {
      if (block_left == 0) {
        const uint64_t len = std::min<uint64_t>(65535, raw_len - written);
        const uint8_t bh[5] = {static_cast<uint8_t>(written + len >= raw_len ? 1 : 0),
                               static_cast<uint8_t>(len & 0xFF), static_cast<uint8_t>(len >> 8),
                               static_cast<uint8_t>(~len & 0xFF),
                               static_cast<uint8_t>((~len >> 8) & 0xFF)};
        emit(bh, 5, false);
        block_left = len;
      }
      const size_t n = static_cast<size_t>(std::min<uint64_t>(block_left, line.size() - pos));
      emit(line.data() + pos, n, true);
      pos += n;
      block_left -= n;
      written += n;
    }
  }
  std::vector<uint8_t> tail;
  put32(&tail, (b << 16) | a);
  emit(tail.data(), 4, false);
  std::vector<uint8_t> crc_bytes;
  put32(&crc_bytes, crc);
  f.write(reinterpret_cast<const char*>(crc_bytes.data()), 4);
  chunk(f, "IEND", {});
  return file.commit(error);
}

// A YAML double-quoted scalar: a file name may hold '#', ': ' or quotes.
std::string yamlQuoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      q += '\\';
    q += c;
  }
  return q + "\"";
}

}  // namespace

OccupancyRows occupancyRows(const DenseMap& map) {
  OccupancyRows rows;
  rows.width = map.width;
  rows.height = map.height;
  rows.resolution = map.resolution;
  rows.origin_x = map.origin_x;
  rows.origin_y = map.origin_y;
  rows.row = [&map](int y, int8_t* out) {
    std::copy_n(&map.occupancy[static_cast<size_t>(y) * map.width], map.width, out);
  };
  return rows;
}

bool saveMapServerFiles(const OccupancyRows& map, const std::string& base, const SaveThresholds& t,
                        std::string* error) {
  const std::string pgm = base + ".pgm", yaml = base + ".yaml";
  AtomicFile pgm_file(pgm);
  if (!pgm_file.ok())
    return fail(error, pgm_file.error());
  std::ostream& f = pgm_file.stream();
  f << "P5\n# CREATOR: minor " << map.resolution << " m/pix\n"
    << map.width << " " << map.height << "\n255\n";
  std::vector<int8_t> cells(static_cast<size_t>(map.width));
  std::vector<char> row(static_cast<size_t>(map.width));
  for (int y = map.height - 1; y >= 0; --y) {  // PGM rows run top (max y) to bottom
    map.row(y, cells.data());
    for (int x = 0; x < map.width; ++x) {
      const int v = cells[x];
      row[x] = static_cast<char>(v >= 0 && v <= t.free ? 254 : (v >= t.occupied ? 0 : 205));
    }
    f.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "resolution: %.6f\norigin: [%.6f, %.6f, 0.000000]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
                map.resolution, map.origin_x, map.origin_y);
  std::string meta = buf;
  if (map.first_scan_stamp >= 0) {
    std::snprintf(buf, sizeof(buf),
                  "# the map frame is the base's pose at this stamp (s); map_server ignores it\n"
                  "first_scan_stamp: %.9f\n",
                  map.first_scan_stamp);
    meta += buf;
  }
  // The image first, so that the YAML never names a PGM that is not there yet.
  if (!pgm_file.commit(error))
    return false;
  return writeFileAtomically(yaml, "image: " + yamlQuoted(baseName(pgm)) + "\n" + meta + "\n",
                             error);
}

bool savePng(const OccupancyRows& map, const std::string& path,
             const std::vector<std::pair<double, double>>& trajectory, std::string* error) {
  const int w = map.width, h = map.height;
  // Trajectory cells by image row, so rows can be drawn one at a time.
  std::vector<std::vector<int>> marks(static_cast<size_t>(h));
  for (const auto& p : trajectory) {
    const int x = static_cast<int>(std::floor((p.first - map.origin_x) / map.resolution));
    const int y = static_cast<int>(std::floor((p.second - map.origin_y) / map.resolution));
    if (x >= 0 && y >= 0 && x < w && y < h)
      marks[static_cast<size_t>(h - 1 - y)].push_back(x);
  }
  std::vector<int8_t> cells(static_cast<size_t>(w));
  return writeRgbPng(
      path, w, h,
      [&](int row, uint8_t* px) {
        map.row(h - 1 - row, cells.data());  // top row = highest y
        for (int x = 0; x < w; ++x) {
          const int v = cells[x];
          const uint8_t g = v < 0 ? 205 : static_cast<uint8_t>(255 - (v * 255) / 100);
          px[3 * x] = px[3 * x + 1] = px[3 * x + 2] = g;
        }
        for (int x : marks[static_cast<size_t>(row)]) {
          px[3 * x] = 220;
          px[3 * x + 1] = 20;
          px[3 * x + 2] = 20;
        }
      },
      error);
}

// MINORGRID1 layout (little-endian): 10-byte magic "MINORGRID1", int32 width,
// int32 height, float64 resolution, float64 origin_x, float64 origin_y, then
// width*height uint16 cell values (row 0 at origin_y), then width*height bytes of
// the observed mask (0 or 1).
bool saveRawGrid(const DenseMap& map, const std::string& path, std::string* error) {
  AtomicFile file(path);
  if (!file.ok())
    return fail(error, file.error());
  std::ostream& f = file.stream();
  const int32_t wh[2] = {map.width, map.height};
  const double geo[3] = {map.resolution, map.origin_x, map.origin_y};
  f.write("MINORGRID1", 10);
  f.write(reinterpret_cast<const char*>(wh), sizeof(wh));
  f.write(reinterpret_cast<const char*>(geo), sizeof(geo));
  f.write(reinterpret_cast<const char*>(map.raw.data()),
          static_cast<std::streamsize>(map.raw.size() * sizeof(uint16_t)));
  f.write(reinterpret_cast<const char*>(map.observed.data()),
          static_cast<std::streamsize>(map.observed.size()));
  return file.commit(error);
}

bool saveRawGrid(const OccupancyGrid& grid, const std::string& path, std::string* error) {
  // The box of the observed cells, from the tiles' observed bits.
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  int bx0, by0, bx1, by1;
  if (grid.bounds(&bx0, &by0, &bx1, &by1))
    for (int y = by0; y <= by1; y += kTileSize)
      for (int x = bx0; x <= bx1; x += kTileSize) {
        const Tile* t = grid.tile(x, y);
        if (!t)
          continue;
        for (int c = 0; c < kTileCells; ++c) {
          if (!((t->observed[c >> 6] >> (c & 63)) & 1U))
            continue;
          const int cx = x + (c & kTileMask), cy = y + (c >> kTileBits);
          if (x1 < x0) {
            x0 = x1 = cx;
            y0 = y1 = cy;
          }
          x0 = std::min(x0, cx);
          y0 = std::min(y0, cy);
          x1 = std::max(x1, cx);
          y1 = std::max(y1, cy);
        }
      }
  if (x1 < x0)
    x0 = y0 = x1 = y1 = 0;  // nothing observed: one unknown cell at the origin
  AtomicFile file(path);
  if (!file.ok())
    return fail(error, file.error());
  std::ostream& f = file.stream();
  const int32_t wh[2] = {x1 - x0 + 1, y1 - y0 + 1};
  const double geo[3] = {grid.resolution(), x0 * grid.resolution(), y0 * grid.resolution()};
  f.write("MINORGRID1", 10);
  f.write(reinterpret_cast<const char*>(wh), sizeof(wh));
  f.write(reinterpret_cast<const char*>(geo), sizeof(geo));
  std::vector<uint16_t> raw(static_cast<size_t>(wh[0]));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x)
      raw[x - x0] = grid.observed(x, y) ? grid.value(x, y) : kCellUnknown;
    f.write(reinterpret_cast<const char*>(raw.data()),
            static_cast<std::streamsize>(raw.size() * sizeof(uint16_t)));
  }
  std::vector<uint8_t> seen(static_cast<size_t>(wh[0]));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x)
      seen[x - x0] = grid.observed(x, y) ? 1 : 0;
    f.write(reinterpret_cast<const char*>(seen.data()), static_cast<std::streamsize>(seen.size()));
  }
  return file.commit(error);
}

bool loadRawGrid(const std::string& path, DenseMap* map, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    return fail(error, "cannot open " + path);
  char magic[10];
  int32_t wh[2];
  double geo[3];
  f.read(magic, 10);
  f.read(reinterpret_cast<char*>(wh), sizeof(wh));
  f.read(reinterpret_cast<char*>(geo), sizeof(geo));
  if (!f || std::memcmp(magic, "MINORGRID1", 10) != 0 || wh[0] <= 0 || wh[1] <= 0)
    return fail(error, path + ": not a MINORGRID1 file");
  DenseMap m;
  m.width = wh[0];
  m.height = wh[1];
  m.resolution = geo[0];
  m.origin_x = geo[1];
  m.origin_y = geo[2];
  const size_t n = static_cast<size_t>(m.width) * m.height;
  m.raw.resize(n);
  m.observed.resize(n);
  f.read(reinterpret_cast<char*>(m.raw.data()), static_cast<std::streamsize>(n * sizeof(uint16_t)));
  f.read(reinterpret_cast<char*>(m.observed.data()), static_cast<std::streamsize>(n));
  if (!f)
    return fail(error, path + ": truncated");
  m.occupancy.resize(n);
  for (size_t i = 0; i < n; ++i)
    m.occupancy[i] = m.observed[i] ? occupancyPercent(m.raw[i]) : -1;
  *map = std::move(m);
  return true;
}

}  // namespace minor
