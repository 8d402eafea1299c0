// VTK XML UnstructuredGrid (.vtu) files.
//
// Reading: ASCII, inline base64 binary, and appended (raw or base64) DataArrays, with or
// without vtkZLibDataCompressor (UInt32 or UInt64 headers, the multi-block layout). The XML is
// scanned by a small tag scanner (no XML library); every malformed input is an IoError.
// Writing: ascii, base64, or base64 + zlib (UInt64 header), Float64 points and Int64 cells.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "reference/io_common.hpp"

namespace revmesh::io::detail {

namespace {

constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();

// ---------------------------------------------------------------------------------------------
// XML tag scanner

struct Attr {
  std::string_view name, value;
};

struct Tag {
  std::string_view name;
  bool closing = false, self_closing = false;
  std::vector<Attr> attrs;
  std::size_t line = 0;
  std::size_t begin = 0;  // position of '<'
  std::size_t end = 0;    // position after '>'

  std::string_view attr(std::string_view n) const {
    for (const Attr& a : attrs)
      if (a.name == n) return a.value;
    return {};
  }
  bool has(std::string_view n) const {
    for (const Attr& a : attrs)
      if (a.name == n) return true;
    return false;
  }
};

inline bool xml_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

class XmlScanner {
 public:
  XmlScanner(std::string_view buf, const std::string& file) : buf_(buf), file_(file) {}

  // Next element tag (comments, processing instructions and declarations skipped).
  bool next(Tag& t) {
    for (;;) {
      std::size_t lt = buf_.find('<', pos_);
      if (lt == std::string_view::npos) {
        pos_ = buf_.size();
        return false;
      }
      pos_ = lt;
      std::string_view rest = buf_.substr(lt);
      if (rest.substr(0, 4) == "<!--") {
        skip_past("-->", lt);
      } else if (rest.substr(0, 9) == "<![CDATA[") {
        skip_past("]]>", lt);
      } else if (rest.substr(0, 2) == "<?") {
        skip_past("?>", lt);
      } else if (rest.substr(0, 2) == "<!") {
        skip_past(">", lt);
      } else {
        parse_tag(t);
        return true;
      }
    }
  }

  std::size_t line_at(std::size_t p) {
    if (p < counted_) {  // never happens for monotone queries; recount from the start
      counted_ = 0;
      line_ = 1;
    }
    p = std::min(p, buf_.size());
    line_ += static_cast<std::size_t>(std::count(buf_.begin() + counted_, buf_.begin() + p, '\n'));
    counted_ = p;
    return line_;
  }
  std::size_t pos() const { return pos_; }
  std::string_view text(std::size_t from, std::size_t to) const {
    return buf_.substr(from, to - from);
  }

 private:
  [[noreturn]] void fail_at(std::size_t p, std::string_view msg) {
    fail_line(file_, line_at(p), msg);
  }
  void skip_past(std::string_view end, std::size_t from) {
    std::size_t e = buf_.find(end, from + 2);
    if (e == std::string_view::npos) fail_at(from, "unterminated XML comment or declaration");
    pos_ = e + end.size();
  }
  void skip_space() {
    while (pos_ < buf_.size() && xml_space(buf_[pos_])) ++pos_;
  }
  static bool name_char(char c) {
    return !xml_space(c) && c != '/' && c != '>' && c != '=' && c != '<' && c != '"' && c != '\'';
  }
  std::string_view name() {
    std::size_t s = pos_;
    while (pos_ < buf_.size() && name_char(buf_[pos_])) ++pos_;
    return buf_.substr(s, pos_ - s);
  }
  void parse_tag(Tag& t) {
    const std::size_t lt = pos_;
    t.attrs.clear();
    t.closing = t.self_closing = false;
    t.begin = lt;
    t.line = line_at(lt);
    ++pos_;
    if (pos_ < buf_.size() && buf_[pos_] == '/') {
      t.closing = true;
      ++pos_;
    }
    t.name = name();
    if (t.name.empty()) fail_at(lt, "malformed XML tag");
    for (;;) {
      skip_space();
      if (pos_ >= buf_.size()) fail_at(lt, "unterminated XML tag <" + printable(t.name) + ">");
      char c = buf_[pos_];
      if (c == '>') {
        ++pos_;
        break;
      }
      if (c == '/' && !t.closing) {
        ++pos_;
        if (pos_ >= buf_.size() || buf_[pos_] != '>')
          fail_at(lt, "malformed XML tag <" + printable(t.name) + ">");
        ++pos_;
        t.self_closing = true;
        break;
      }
      if (t.closing) fail_at(lt, "malformed closing tag </" + printable(t.name) + ">");
      std::string_view an = name();
      if (an.empty()) fail_at(lt, "malformed attribute in <" + printable(t.name) + ">");
      skip_space();
      if (pos_ >= buf_.size() || buf_[pos_] != '=')
        fail_at(lt, "attribute " + printable(an) + " has no value");
      ++pos_;
      skip_space();
      if (pos_ >= buf_.size() || (buf_[pos_] != '"' && buf_[pos_] != '\''))
        fail_at(lt, "attribute " + printable(an) + " value is not quoted");
      char q = buf_[pos_++];
      std::size_t e = buf_.find(q, pos_);
      if (e == std::string_view::npos) fail_at(lt, "unterminated attribute value");
      t.attrs.push_back({an, buf_.substr(pos_, e - pos_)});
      pos_ = e + 1;
    }
    t.end = pos_;
  }

  std::string_view buf_;
  const std::string& file_;
  std::size_t pos_ = 0;
  std::size_t counted_ = 0;
  std::size_t line_ = 1;
};

// ---------------------------------------------------------------------------------------------
// Data types and decoding

enum class DType { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64, bad };

DType dtype_of(std::string_view s) {
  if (s == "Int8") return DType::i8;
  if (s == "UInt8") return DType::u8;
  if (s == "Int16") return DType::i16;
  if (s == "UInt16") return DType::u16;
  if (s == "Int32") return DType::i32;
  if (s == "UInt32") return DType::u32;
  if (s == "Int64") return DType::i64;
  if (s == "UInt64") return DType::u64;
  if (s == "Float32") return DType::f32;
  if (s == "Float64") return DType::f64;
  return DType::bad;
}

std::size_t size_of(DType t) {
  switch (t) {
    case DType::i8:
    case DType::u8:
      return 1;
    case DType::i16:
    case DType::u16:
      return 2;
    case DType::i32:
    case DType::u32:
    case DType::f32:
      return 4;
    default:
      return 8;
  }
}

int b64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Decodes base64 group by group, so that separately padded streams written one after the
// other (header, then data, as VTK does) decode to the concatenation of their bytes.
class B64Stream {
 public:
  explicit B64Stream(std::string_view s) : s_(s) { out_.reserve(s.size() / 4 * 3 + 3); }
  // Decodes until out() holds at least n bytes; false if the text ends first.
  // Throws the message through err on invalid characters.
  bool need(std::size_t n, std::string& err) {
    while (out_.size() < n) {
      char g[4];
      int k = 0;
      while (k < 4 && p_ < s_.size()) {
        char c = s_[p_++];
        if (xml_space(c)) continue;
        g[k++] = c;
      }
      if (k == 0) return false;
      if (k < 4) {
        err = "truncated base64 data";
        return false;
      }
      int v[4];
      int pad = 0;
      for (int i = 0; i < 4; ++i) {
        if (g[i] == '=') {
          if (i < 2) {
            err = "invalid base64 padding";
            return false;
          }
          v[i] = 0;
          ++pad;
        } else {
          if (pad) {
            err = "invalid base64 padding";
            return false;
          }
          v[i] = b64_value(static_cast<unsigned char>(g[i]));
          if (v[i] < 0) {
            err = "invalid base64 character '" + printable(std::string_view(&g[i], 1)) + "'";
            return false;
          }
        }
      }
      unsigned w =
          (unsigned(v[0]) << 18) | (unsigned(v[1]) << 12) | (unsigned(v[2]) << 6) | unsigned(v[3]);
      out_ += static_cast<char>((w >> 16) & 0xff);
      if (pad < 2) out_ += static_cast<char>((w >> 8) & 0xff);
      if (pad < 1) out_ += static_cast<char>(w & 0xff);
    }
    return true;
  }
  const std::string& out() const { return out_; }

 private:
  std::string_view s_;
  std::size_t p_ = 0;
  std::string out_;
};

// A byte source for binary arrays: raw bytes or a base64 stream, read as a growing prefix.
class Bytes {
 public:
  explicit Bytes(std::string_view raw) : raw_(raw), is_raw_(true) {}
  explicit Bytes(B64Stream* b64) : b64_(b64), is_raw_(false) {}
  // The first n bytes, or false (err set) if there are not that many.
  bool prefix(std::size_t n, std::string_view& out, std::string& err) {
    if (is_raw_) {
      if (raw_.size() < n) {
        err = "binary data truncated";
        return false;
      }
      out = raw_.substr(0, n);
      return true;
    }
    if (!b64_->need(n, err)) {
      if (err.empty()) err = "binary data truncated";
      return false;
    }
    out = std::string_view(b64_->out()).substr(0, n);
    return true;
  }

 private:
  std::string_view raw_;
  B64Stream* b64_ = nullptr;
  bool is_raw_;
};

struct ArrayInfo {
  Tag tag;
  std::string section;                  // Points, Cells, PointData, CellData, other
  std::vector<std::string_view> texts;  // text directly inside the DataArray
};

struct FileInfo {
  bool little_endian = true;
  std::size_t header_size = 4;
  bool zlib = false;
  std::string_view appended;  // appended data after '_' (raw or base64)
  bool appended_raw = true;
  bool have_appended = false;
};

std::uint64_t read_uint(const char* p, std::size_t n, bool little) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = little ? n - 1 - i : i;
    v = (v << 8) | static_cast<unsigned char>(p[k]);
  }
  return v;
}

class VtuReader {
 public:
  VtuReader(const std::string& file, const std::string& buf) : file_(file), buf_(buf) {}

  RawMesh read() {
    // Appended data may hold any bytes, '<' included: cut it off before scanning tags.
    std::string_view xml = buf_;
    std::size_t app = xml.find("<AppendedData");
    if (app != std::string_view::npos) {
      std::size_t gt = xml.find('>', app);
      if (gt == std::string_view::npos) fail_file(file_, "unterminated <AppendedData> tag");
      XmlScanner hs(xml.substr(app, gt + 1 - app), file_);
      Tag at;
      if (!hs.next(at)) fail_file(file_, "malformed <AppendedData> tag");
      std::string_view enc = at.attr("encoding");
      if (enc == "raw" || enc.empty())
        info_.appended_raw = true;
      else if (enc == "base64")
        info_.appended_raw = false;
      else
        fail_file(file_, "AppendedData encoding '" + printable(enc) + "' not supported");
      std::size_t us = xml.find('_', gt + 1);
      if (us == std::string_view::npos) fail_file(file_, "AppendedData has no '_' marker");
      for (std::size_t i = gt + 1; i < us; ++i)
        if (!xml_space(xml[i])) fail_file(file_, "junk before the AppendedData '_' marker");
      std::size_t end = xml.rfind("</AppendedData>");
      if (end == std::string_view::npos || end < us + 1) end = xml.size();
      info_.appended = xml.substr(us + 1, end - us - 1);
      info_.have_appended = true;
      xml = xml.substr(0, app);
    }
    scan(xml);
    return build();
  }

 private:
  void scan(std::string_view xml) {
    XmlScanner xs(xml, file_);
    Tag t;
    bool have_vtkfile = false, in_piece = false;
    int pieces = 0;
    std::string section;
    ArrayInfo* cur = nullptr;  // open DataArray
    int child_depth = 0;       // open elements inside the DataArray
    std::size_t last_end = 0;
    while (xs.next(t)) {
      if (cur && child_depth == 0 && t.begin > last_end)
        cur->texts.push_back(xs.text(last_end, t.begin));
      last_end = t.end;
      if (!have_vtkfile) {
        if (t.closing || t.name != "VTKFile")
          fail_line(file_, t.line, "not a VTK XML file: expected <VTKFile>");
        have_vtkfile = true;
        std::string_view type = t.attr("type");
        if (type != "UnstructuredGrid")
          fail_line(file_, t.line,
                    "VTK file type '" + printable(type) + "' is not UnstructuredGrid");
        std::string_view bo = t.attr("byte_order");
        if (bo == "BigEndian")
          info_.little_endian = false;
        else if (!bo.empty() && bo != "LittleEndian")
          fail_line(file_, t.line, "unknown byte_order '" + printable(bo) + "'");
        std::string_view ht = t.attr("header_type");
        if (ht == "UInt64")
          info_.header_size = 8;
        else if (!ht.empty() && ht != "UInt32")
          fail_line(file_, t.line, "header_type '" + printable(ht) + "' not supported");
        std::string_view comp = t.attr("compressor");
        if (comp == "vtkZLibDataCompressor")
          info_.zlib = true;
        else if (!comp.empty())
          fail_line(file_, t.line, "compressor '" + printable(comp) + "' not supported");
        continue;
      }
      if (cur) {
        if (t.closing && t.name == "DataArray" && child_depth == 0) {
          cur = nullptr;
        } else if (t.name == "DataArray") {
          fail_line(file_, t.line, "DataArray inside a DataArray");
        } else if (t.closing) {
          if (child_depth == 0)
            fail_line(file_, t.line, "unexpected </" + printable(t.name) + "> in a DataArray");
          --child_depth;
        } else if (!t.self_closing) {
          ++child_depth;
        }
        continue;
      }
      if (t.name == "Piece") {
        if (t.closing) {
          in_piece = false;
          continue;
        }
        if (++pieces > 1) fail_line(file_, t.line, "more than one Piece is not supported");
        npoints_ = attr_count(t, "NumberOfPoints");
        ncells_ = attr_count(t, "NumberOfCells");
        piece_line_ = t.line;
        in_piece = !t.self_closing;
      } else if (t.name == "Points" || t.name == "Cells" || t.name == "PointData" ||
                 t.name == "CellData" || t.name == "FieldData") {
        if (t.closing)
          section.clear();
        else if (!t.self_closing)
          section = std::string(t.name);
      } else if (t.name == "DataArray") {
        if (t.closing) fail_line(file_, t.line, "unexpected </DataArray>");
        arrays_.push_back({t, in_piece ? section : std::string("other"), {}});
        if (!t.self_closing) {
          cur = &arrays_.back();
          child_depth = 0;
        }
      }
    }
    if (!have_vtkfile) fail_line(file_, 1, "not a VTK XML file: no <VTKFile> element");
    if (cur) fail_line(file_, cur->tag.line, "unterminated DataArray");
    if (pieces == 0) fail_file(file_, "no <Piece> element");
  }

  std::int64_t attr_count(const Tag& t, std::string_view n) {
    std::string_view v = t.attr(n);
    std::int64_t x = 0;
    if (parse_int64(v, x) != NumStatus::ok || x < 0 || x > kMaxCount)
      fail_line(file_, t.line, "invalid " + std::string(n) + " '" + printable(v) + "'");
    return x;
  }

  const ArrayInfo* find(std::string_view section, std::string_view name, bool first) const {
    for (const ArrayInfo& a : arrays_)
      if (a.section == section && (first || a.tag.attr("Name") == name)) return &a;
    return nullptr;
  }

  [[noreturn]] void fail_array(const ArrayInfo& a, std::string_view msg) const {
    std::string_view n = a.tag.attr("Name");
    fail_line(file_, a.tag.line,
              "DataArray '" + printable(n.empty() ? std::string_view("?") : n) +
                  "': " + std::string(msg));
  }

  // The array's text: a view of the file when it is one piece, else joined into holder.
  std::string_view joined_text(const ArrayInfo& a, std::string& holder) const {
    if (a.texts.size() == 1) return a.texts[0];
    for (std::string_view t : a.texts) holder += t;
    return holder;
  }

  // Decodes a binary array (after base64 or raw) into exactly nbytes of data.
  std::string decode_binary(const ArrayInfo& a, Bytes& src, std::size_t nbytes) const {
    const std::size_t hs = info_.header_size;
    std::string err;
    std::string_view pre;
    auto need = [&](std::size_t n) {
      if (!src.prefix(n, pre, err)) fail_array(a, err);
    };
    auto word = [&](std::size_t i) {
      return read_uint(pre.data() + i * hs, hs, info_.little_endian);
    };
    if (!info_.zlib) {
      need(hs);
      std::uint64_t n = word(0);
      if (n != nbytes)
        fail_array(a, "holds " + std::to_string(n) + " bytes, expected " + std::to_string(nbytes));
      need(hs + nbytes);
      return std::string(pre.substr(hs, nbytes));
    }
    need(3 * hs);
    std::uint64_t nb = word(0), bs = word(1), last = word(2);
    if (nb > (std::uint64_t(1) << 32) || bs > (std::uint64_t(1) << 32) || last > bs)
      fail_array(a, "invalid compression header");
    std::uint64_t total = nb == 0 ? 0 : (nb - 1) * bs + (last == 0 ? bs : last);
    if (total != nbytes)
      fail_array(a,
                 "holds " + std::to_string(total) + " bytes, expected " + std::to_string(nbytes));
    std::size_t hlen = static_cast<std::size_t>((3 + nb) * hs);
    need(hlen);
    std::vector<std::uint64_t> cs(static_cast<std::size_t>(nb));
    std::uint64_t csum = 0;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      cs[i] = word(3 + i);
      if (cs[i] > (std::uint64_t(1) << 32)) fail_array(a, "invalid compressed block size");
      csum += cs[i];
    }
    need(hlen + static_cast<std::size_t>(csum));
    // Deflate expands at most 1032:1: reject a header that claims more before allocating it.
    for (std::size_t i = 0; i < cs.size(); ++i) {
      std::uint64_t want = (i + 1 == cs.size()) ? nbytes - i * bs : bs;
      if (want > 1032 * cs[i] + 64)
        fail_array(a, "zlib block " + std::to_string(i) + " claims " + std::to_string(want) +
                          " bytes from " + std::to_string(cs[i]) + " compressed bytes");
    }
    std::string out(nbytes, '\0');
    std::size_t in_off = hlen, out_off = 0;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      std::size_t want = (i + 1 == cs.size()) ? static_cast<std::size_t>(nbytes - out_off)
                                              : static_cast<std::size_t>(bs);
      uLongf dest_len = static_cast<uLongf>(want);
      int rc = ::uncompress(reinterpret_cast<Bytef*>(out.data() + out_off), &dest_len,
                            reinterpret_cast<const Bytef*>(pre.data() + in_off),
                            static_cast<uLong>(cs[i]));
      if (rc != Z_OK || dest_len != want)
        fail_array(a, "zlib block " + std::to_string(i) + " does not decompress");
      in_off += static_cast<std::size_t>(cs[i]);
      out_off += want;
    }
    return out;
  }

  // Reads an array of count values, as doubles or integers (ints out of int64: -1).
  template <class T>
  std::vector<T> values(const ArrayInfo& a, std::size_t count) const {
    DType dt = dtype_of(a.tag.attr("type"));
    if (dt == DType::bad) fail_array(a, "unknown type '" + printable(a.tag.attr("type")) + "'");
    std::string_view fmt = a.tag.attr("format");
    std::vector<T> out;
    if (fmt == "ascii") {
      std::string holder;
      std::string_view text = joined_text(a, holder);
      out.reserve(std::min(count, text.size() / 2 + 1));
      std::size_t p = 0, line = a.tag.line;
      // the text starts right after the tag; count its newlines for error lines
      while (out.size() < count) {
        while (p < text.size() && xml_space(text[p])) {
          if (text[p] == '\n') ++line;
          ++p;
        }
        if (p >= text.size())
          fail_array(a, "holds " + std::to_string(out.size()) + " values, expected " +
                            std::to_string(count));
        std::size_t s = p;
        while (p < text.size() && !xml_space(text[p])) ++p;
        std::string_view tok(text.data() + s, p - s);
        if constexpr (std::is_same_v<T, double>) {
          double v = 0;
          NumStatus st = parse_double(tok, v);
          if (st == NumStatus::not_finite)
            fail_line(file_, line, "NaN or infinite value '" + printable(tok) + "'");
          if (st != NumStatus::ok)
            fail_line(file_, line, "invalid number '" + printable(tok) + "'");
          out.push_back(v);
        } else {
          std::int64_t v = 0;
          if (parse_int64(tok, v) != NumStatus::ok)
            fail_line(file_, line, "invalid integer '" + printable(tok) + "'");
          out.push_back(v);
        }
      }
      while (p < text.size() && xml_space(text[p])) ++p;
      if (p < text.size())
        fail_array(a, "holds more than the expected " + std::to_string(count) + " values");
      return out;
    }
    const std::size_t es = size_of(dt);
    if (count > (std::size_t(1) << 40) / es) fail_array(a, "too large");
    const std::size_t nbytes = count * es;
    std::string data;
    if (fmt == "binary") {
      std::string holder;
      B64Stream b64(joined_text(a, holder));
      Bytes src(&b64);
      data = decode_binary(a, src, nbytes);
    } else if (fmt == "appended") {
      if (!info_.have_appended) fail_array(a, "format appended but no AppendedData");
      std::int64_t off = 0;
      if (parse_int64(a.tag.attr("offset"), off) != NumStatus::ok || off < 0 ||
          static_cast<std::uint64_t>(off) > info_.appended.size())
        fail_array(a, "invalid offset '" + printable(a.tag.attr("offset")) + "'");
      std::string_view rest = info_.appended.substr(static_cast<std::size_t>(off));
      if (info_.appended_raw) {
        Bytes src(rest);
        data = decode_binary(a, src, nbytes);
      } else {
        B64Stream b64(rest);
        Bytes src(&b64);
        data = decode_binary(a, src, nbytes);
      }
    } else {
      fail_array(a, "unknown format '" + printable(fmt) + "'");
    }
    out.resize(count);
    const bool le = info_.little_endian;
    for (std::size_t i = 0; i < count; ++i) {
      const char* p = data.data() + i * es;
      std::uint64_t u = read_uint(p, es, le);
      T v{};
      switch (dt) {
        case DType::i8:
          v = static_cast<T>(static_cast<std::int8_t>(u));
          break;
        case DType::i16:
          v = static_cast<T>(static_cast<std::int16_t>(u));
          break;
        case DType::i32:
          v = static_cast<T>(static_cast<std::int32_t>(u));
          break;
        case DType::i64:
          v = static_cast<T>(static_cast<std::int64_t>(u));
          break;
        case DType::u8:
        case DType::u16:
        case DType::u32:
          v = static_cast<T>(u);
          break;
        case DType::u64:
          if constexpr (std::is_same_v<T, double>)
            v = static_cast<double>(u);
          else
            v = u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                    ? -1
                    : static_cast<std::int64_t>(u);
          break;
        case DType::f32: {
          float f;
          std::uint32_t w = static_cast<std::uint32_t>(u);
          std::memcpy(&f, &w, 4);
          if constexpr (std::is_same_v<T, double>)
            v = static_cast<double>(f);
          else
            fail_array(a, "floating-point data where integers are expected");
          break;
        }
        case DType::f64: {
          double f;
          std::memcpy(&f, &u, 8);
          if constexpr (std::is_same_v<T, double>)
            v = f;
          else
            fail_array(a, "floating-point data where integers are expected");
          break;
        }
        default:
          break;
      }
      if constexpr (std::is_same_v<T, double>)
        if (!std::isfinite(v)) fail_array(a, "NaN or infinite value at index " + std::to_string(i));
      out[i] = v;
    }
    return out;
  }

  std::int64_t components(const ArrayInfo& a) const {
    std::string_view c = a.tag.attr("NumberOfComponents");
    if (c.empty()) return 1;
    std::int64_t n = 0;
    if (parse_int64(c, n) != NumStatus::ok || n < 1 || n > 9)
      fail_array(a, "invalid NumberOfComponents '" + printable(c) + "'");
    return n;
  }

  RawMesh build() {
    const std::size_t np = static_cast<std::size_t>(npoints_);
    const std::size_t nc = static_cast<std::size_t>(ncells_);
    const ArrayInfo* pts = find("Points", "", true);
    if (!pts) fail_line(file_, piece_line_, "Piece has no Points DataArray");
    if (components(*pts) != 3) fail_array(*pts, "Points must have 3 components");
    std::vector<double> xyz = values<double>(*pts, 3 * np);

    const ArrayInfo* conn = find("Cells", "connectivity", false);
    const ArrayInfo* offs = find("Cells", "offsets", false);
    const ArrayInfo* types = find("Cells", "types", false);
    if (!conn || !offs || !types)
      fail_line(file_, piece_line_, "Cells need connectivity, offsets and types DataArrays");
    std::vector<std::int64_t> off = values<std::int64_t>(*offs, nc);
    std::vector<std::int64_t> ty = values<std::int64_t>(*types, nc);
    std::int64_t nconn = nc ? off.back() : 0;
    if (nconn < 0 || nconn > 16 * kMaxCount)
      fail_array(*offs, "invalid last offset " + std::to_string(nconn));
    std::vector<std::int64_t> cv = values<std::int64_t>(*conn, static_cast<std::size_t>(nconn));

    std::vector<double> mat;
    if (const ArrayInfo* ma = find("PointData", "material", false)) {
      std::int64_t k = components(*ma);
      if (k != 3 && k != 2) fail_array(*ma, "material must have 3 components");
      std::vector<double> v = values<double>(*ma, static_cast<std::size_t>(k) * np);
      if (k == 3) {
        mat = std::move(v);
      } else {
        mat.assign(3 * np, 0.0);
        for (std::size_t i = 0; i < np; ++i) {
          mat[3 * i] = v[2 * i];
          mat[3 * i + 1] = v[2 * i + 1];
        }
      }
    }

    std::vector<std::int32_t> tris, tets;
    CellNames names;  // cell indices, as ParaView numbers cells
    std::int64_t start = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      std::int64_t end = off[c];
      auto bad = [&](const std::string& msg) {
        fail_file(file_, "element " + std::to_string(c) + ": " + msg);
      };
      if (end < start || end > nconn) bad("invalid offset " + std::to_string(end));
      std::int64_t n = end - start, type = ty[c];
      std::vector<std::int32_t>* out = nullptr;
      if (type == 10) {
        if (n != 4) bad("tetrahedron with " + std::to_string(n) + " vertices");
        out = &tets;
      } else if (type == 5) {
        if (n != 3) bad("triangle with " + std::to_string(n) + " vertices");
        out = &tris;
      } else if (type < 1 || type > 4) {
        bad("cell type " + std::to_string(type) +
            " not supported (5 triangle, 10 tetrahedron; 1-4 skipped)");
      }
      if (out) {
        (out == &tets ? names.tets : names.tris).push_back(static_cast<std::int64_t>(c));
        for (std::int64_t j = start; j < end; ++j) {
          std::int64_t id = cv[static_cast<std::size_t>(j)];
          if (id < 0 || id >= npoints_)
            bad("vertex id " + std::to_string(id) + " out of range [0, " +
                std::to_string(npoints_ - 1) + "]");
          out->push_back(static_cast<std::int32_t>(id));
        }
      }
      start = end;
    }
    return finish_mesh(file_, std::move(xyz), std::move(mat), std::move(tris), std::move(tets),
                       std::move(names));
  }

  const std::string& file_;
  const std::string& buf_;
  FileInfo info_;
  std::vector<ArrayInfo> arrays_;
  std::int64_t npoints_ = 0, ncells_ = 0;
  std::size_t piece_line_ = 1;
};

// ---------------------------------------------------------------------------------------------
// Writing

const char* kB64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

void append_base64(std::string& s, const unsigned char* p, std::size_t n) {
  std::size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    unsigned w = (unsigned(p[i]) << 16) | (unsigned(p[i + 1]) << 8) | p[i + 2];
    s += kB64[(w >> 18) & 63];
    s += kB64[(w >> 12) & 63];
    s += kB64[(w >> 6) & 63];
    s += kB64[w & 63];
  }
  if (n - i == 1) {
    unsigned w = unsigned(p[i]) << 16;
    s += kB64[(w >> 18) & 63];
    s += kB64[(w >> 12) & 63];
    s += "==";
  } else if (n - i == 2) {
    unsigned w = (unsigned(p[i]) << 16) | (unsigned(p[i + 1]) << 8);
    s += kB64[(w >> 18) & 63];
    s += kB64[(w >> 12) & 63];
    s += kB64[(w >> 6) & 63];
    s += '=';
  }
}

void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}

// The content of a binary DataArray (little-endian bytes already laid out in raw).
void append_binary(std::string& s, const std::string& raw, bool zlib) {
  if (!zlib) {
    std::string b;
    b.reserve(8 + raw.size());
    put_u64(b, raw.size());
    b += raw;
    append_base64(s, reinterpret_cast<const unsigned char*>(b.data()), b.size());
    return;
  }
  const std::size_t bs = 32768;
  const std::size_t nb = (raw.size() + bs - 1) / bs;
  std::string header, body;
  put_u64(header, nb);
  put_u64(header, bs);
  put_u64(header, nb == 0 ? 0 : raw.size() - (nb - 1) * bs);
  std::vector<unsigned char> tmp(compressBound(bs));
  for (std::size_t b = 0; b < nb; ++b) {
    std::size_t n = std::min(bs, raw.size() - b * bs);
    uLongf len = static_cast<uLongf>(tmp.size());
    int rc = ::compress2(tmp.data(), &len, reinterpret_cast<const Bytef*>(raw.data() + b * bs),
                         static_cast<uLong>(n), Z_DEFAULT_COMPRESSION);
    if (rc != Z_OK) throw IoError("zlib compression failed");
    put_u64(header, len);
    body.append(reinterpret_cast<const char*>(tmp.data()), len);
  }
  append_base64(s, reinterpret_cast<const unsigned char*>(header.data()), header.size());
  append_base64(s, reinterpret_cast<const unsigned char*>(body.data()), body.size());
}

template <class T>
void raw_append(std::string& raw, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (checked below)
  raw.append(b, sizeof(T));
}

// One DataArray element. values() yields the ith value as double, int64 or uint8.
template <class T, class F>
void data_array(std::string& s, const char* type, const char* name, int comps, std::size_t n,
                VtuEncoding enc, F value) {
  s += "        <DataArray type=\"";
  s += type;
  s += "\" Name=\"";
  s += name;
  s += '"';
  if (comps > 1) {
    s += " NumberOfComponents=\"";
    append_int(s, comps);
    s += '"';
  }
  s += enc == VtuEncoding::ascii ? " format=\"ascii\">\n" : " format=\"binary\">\n";
  if (enc == VtuEncoding::ascii) {
    const std::size_t per_line = comps > 1 ? static_cast<std::size_t>(comps) : 8;
    for (std::size_t i = 0; i < n; ++i) {
      s += (i % per_line == 0) ? "          " : " ";
      T v = value(i);
      if constexpr (std::is_same_v<T, double>)
        append_double(s, v);
      else
        append_int(s, static_cast<std::int64_t>(v));
      if (i % per_line == per_line - 1 || i + 1 == n) s += '\n';
    }
  } else {
    std::string raw;
    raw.reserve(n * sizeof(T));
    for (std::size_t i = 0; i < n; ++i) raw_append<T>(raw, value(i));
    s += "          ";
    append_binary(s, raw, enc == VtuEncoding::base64_zlib);
    s += '\n';
  }
  s += "        </DataArray>\n";
}

}  // namespace

RawMesh read_vtu(const std::string& file, const std::string& buf) {
  return VtuReader(file, buf).read();
}

std::string write_vtu(const RawMesh& m, VtuEncoding enc) {
  static_assert(sizeof(double) == 8);
  {
    const std::uint32_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    if (b != 1) throw IoError("vtu writing needs a little-endian host");
  }
  const std::size_t nv = m.num_vertices(), nc = m.num_cells();
  const int d = m.dim, k = m.dim + 1;
  std::string s;
  s.reserve(1024 + nv * (enc == VtuEncoding::ascii ? 70 : 40) + nc * 50);
  s += "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\"";
  if (enc == VtuEncoding::base64_zlib) s += " compressor=\"vtkZLibDataCompressor\"";
  s += ">\n  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"";
  append_int(s, static_cast<std::int64_t>(nv));
  s += "\" NumberOfCells=\"";
  append_int(s, static_cast<std::int64_t>(nc));
  s += "\">\n";
  auto coord = [d](const std::vector<double>& v) {
    return [&v, d](std::size_t i) {
      std::size_t p = i / 3, c = i % 3;
      return static_cast<int>(c) < d ? v[p * d + c] : 0.0;
    };
  };
  auto fields = [&](const std::vector<RawMesh::Field>& fs) {
    for (const RawMesh::Field& f : fs) {
      const std::size_t n = f.values.size();
      if (f.integer)
        data_array<std::int64_t>(s, "Int64", f.name.c_str(), f.components, n, enc,
                                 [&](std::size_t i) { return std::int64_t(f.values[i]); });
      else
        data_array<double>(s, "Float64", f.name.c_str(), f.components, n, enc,
                           [&](std::size_t i) { return f.values[i]; });
    }
  };
  if (!m.material.empty() || !m.point_fields.empty()) {
    s += "      <PointData>\n";
    if (!m.material.empty())
      data_array<double>(s, "Float64", "material", 3, 3 * nv, enc, coord(m.material));
    fields(m.point_fields);
    s += "      </PointData>\n";
  }
  if (!m.cell_fields.empty()) {
    s += "      <CellData>\n";
    fields(m.cell_fields);
    s += "      </CellData>\n";
  }
  s += "      <Points>\n";
  data_array<double>(s, "Float64", "Points", 3, 3 * nv, enc, coord(m.world));
  s += "      </Points>\n      <Cells>\n";
  data_array<std::int64_t>(s, "Int64", "connectivity", 1, m.cells.size(), enc,
                           [&](std::size_t i) { return std::int64_t{m.cells[i]}; });
  data_array<std::int64_t>(s, "Int64", "offsets", 1, nc, enc,
                           [&](std::size_t i) { return static_cast<std::int64_t>((i + 1) * k); });
  const std::uint8_t type = d == 3 ? 10 : 5;
  data_array<std::uint8_t>(s, "UInt8", "types", 1, nc, enc, [&](std::size_t) { return type; });
  s += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return s;
}

}  // namespace revmesh::io::detail
