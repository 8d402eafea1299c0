// VTK XML UnstructuredGrid (.vtu) files.
//
// Reading: ASCII, inline base64 binary, and appended (raw or base64) DataArrays, with or
// without vtkZLibDataCompressor (UInt32 or UInt64 headers, the multi-block layout). The XML
// (the file up to any appended data) is parsed by pugixml, in place in the file's buffer; every
// malformed input is an IoError.
// Writing: ascii, base64, or base64 + zlib (UInt64 header), Float64 points and Int64 cells.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <pugixml.hpp>

#include "reference/io/io_common.hpp"

namespace revmesh::io::detail {

namespace {

constexpr std::int64_t kMaxCount = std::numeric_limits<std::int32_t>::max();

// ---------------------------------------------------------------------------------------------
// XML helpers (pugixml)

inline bool xml_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

// Line breaks in [p, end), counted in blocks of 240 bytes (a multiple of the vector width, and
// below 256 for a byte-sized counter): compilers vectorise that loop, several times faster
// than std::count.
std::size_t count_newlines(const char* p, const char* end) {
  std::size_t n = 0;
  while (p < end) {
    const char* block = p + std::min<std::size_t>(static_cast<std::size_t>(end - p), 240);
    unsigned char c = 0;
    for (; p < block; ++p) c += *p == '\n';
    n += c;
  }
  return n;
}

// No entity expansion, no end-of-line or attribute normalisation: names, attribute values and
// text are the file's bytes. CDATA sections count as text; comments, processing instructions and
// declarations are skipped.
constexpr unsigned kXmlOptions = pugi::parse_minimal | pugi::parse_cdata;

// An attribute's value, "" when the attribute is absent.
std::string_view attr(pugi::xml_node n, const char* name) {
  return n.attribute(name).value();
}

bool is_element(pugi::xml_node n, std::string_view name) {
  return n.type() == pugi::node_element && name == n.name();
}

pugi::xml_node first_element(pugi::xml_node parent) {
  pugi::xml_node n = parent.first_child();
  while (n && n.type() != pugi::node_element) n = n.next_sibling();
  return n;
}

// The node after n in document order; n's subtree is skipped unless descend.
pugi::xml_node next_in_order(pugi::xml_node n, bool descend) {
  if (descend && n.first_child()) return n.first_child();
  while (n && !n.next_sibling()) n = n.parent();
  return n ? n.next_sibling() : n;
}

// The reader's message for a pugixml error. at_end: parsing stopped at the end of the input.
std::string xml_error_message(pugi::xml_parse_status s, bool at_end, const char* what) {
  switch (s) {
    case pugi::status_bad_pi:
    case pugi::status_bad_comment:
    case pugi::status_bad_cdata:
    case pugi::status_bad_doctype:
      return at_end ? "unterminated XML comment or declaration"
                    : "malformed XML comment or declaration";
    case pugi::status_unrecognized_tag:
    case pugi::status_bad_start_element:
      return at_end ? "unterminated XML tag" : "malformed XML tag";
    case pugi::status_bad_attribute:
      return at_end ? "unterminated XML tag" : "malformed XML attribute";
    case pugi::status_bad_end_element:
      return at_end ? "unterminated closing tag" : "malformed closing tag";
    case pugi::status_end_element_mismatch:
      return at_end ? "unterminated XML element (closing tag missing)" : "mismatched closing tag";
    default:
      return std::string("XML error: ") + what;
  }
}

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
//
// Only a window of the decoded bytes is held: drop_before() forgets the bytes before a
// position, so that a large array is decoded in pieces, not into a copy of its own size.
class B64Stream {
 public:
  explicit B64Stream(std::string_view s) : s_(s) {}
  // Decodes until the bytes before position n are all decoded; false if the text ends
  // first. Throws the message through err on invalid characters.
  bool need(std::size_t n, std::string& err) {
    while (dropped_ + out_.size() < n) {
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
  // The decoded bytes [from, from + n) (decoded by need(from + n), not dropped).
  std::string_view bytes(std::size_t from, std::size_t n) const {
    return std::string_view(out_).substr(from - dropped_, n);
  }
  // False if the text is too short to decode to n bytes (four characters make three).
  bool may_hold(std::size_t n) const { return s_.size() / 4 >= (n + 2) / 3; }
  // Forgets the decoded bytes before position n (at most those decoded).
  void drop_before(std::size_t n) {
    if (n <= dropped_) return;
    const std::size_t k = std::min(n - dropped_, out_.size());
    out_.erase(0, k);
    dropped_ += k;
  }

 private:
  std::string_view s_;
  std::size_t p_ = 0;
  std::string out_;          // decoded bytes from position dropped_ on
  std::size_t dropped_ = 0;  // decoded bytes forgotten
};

// A byte source for binary arrays: raw bytes or a base64 stream, read front to back.
class Bytes {
 public:
  explicit Bytes(std::string_view raw) : raw_(raw), is_raw_(true) {}
  explicit Bytes(B64Stream* b64) : b64_(b64), is_raw_(false) {}
  // False if there cannot be n bytes (a necessary condition, without decoding them).
  bool may_hold(std::size_t n) const { return is_raw_ ? raw_.size() >= n : b64_->may_hold(n); }
  // The n bytes from position `from`, or false (err set) if there are not that many. The
  // bytes before `from` are not asked for again.
  bool window(std::size_t from, std::size_t n, std::string_view& out, std::string& err) {
    if (is_raw_) {
      if (raw_.size() < from + n) {
        err = "binary data truncated";
        return false;
      }
      out = raw_.substr(from, n);
      return true;
    }
    b64_->drop_before(from);
    if (!b64_->need(from + n, err)) {
      if (err.empty()) err = "binary data truncated";
      return false;
    }
    out = b64_->bytes(from, n);
    return true;
  }

 private:
  std::string_view raw_;
  B64Stream* b64_ = nullptr;
  bool is_raw_;
};

struct ArrayInfo {
  pugi::xml_node node;
  std::string_view section;             // Points, Cells, PointData, CellData, FieldData, other
  std::vector<std::string_view> texts;  // text (and CDATA) directly inside the DataArray
  std::ptrdiff_t offset = 0;            // pugixml offsets, for error lines: the tag,
  std::ptrdiff_t text_offset = 0;       // and the start of the first text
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
  // buf is parsed in place: pugixml writes its string terminators into it.
  VtuReader(const std::string& file, std::string& buf) : file_(file), buf_(buf) {}

  RawMesh read() {
    xml_end_ = xml_part();
    index_lines();
    buf_[xml_end_] = '\0';  // pugixml's terminator (buf_[size()] is one already)
    const pugi::xml_parse_result r =
        doc_.load_buffer_inplace(buf_.data(), xml_end_ + 1, kXmlOptions, pugi::encoding_utf8);
    const pugi::xml_node root = first_element(doc_);
    if (!root) {
      if (r.status != pugi::status_no_document_element) fail_xml(r);
      fail_line(file_, 1, "not a VTK XML file: no <VTKFile> element");
    }
    // After an error pugixml keeps the tree parsed so far; a broken start tag is its last
    // element. So the header is judged first unless it may be that broken tag.
    const bool broken_tag =
        r.status == pugi::status_bad_start_element || r.status == pugi::status_bad_attribute;
    if (r || root.first_child() || !broken_tag) header(root);
    if (!r && !ends_in_appended_data(r, root)) fail_xml(r);
    bool descend = true;
    for (pugi::xml_node n = root; n; n = next_in_order(n, descend))
      descend = n.type() != pugi::node_element || visit(n);
    if (pieces_ == 0) fail_file(file_, "no <Piece> element");
    return build();
  }

 private:
  // The length of the XML part: the whole file, or, when there is appended data (any bytes,
  // '<' included), up to the '>' of <AppendedData ...>. Only that part is parsed, as VTK does;
  // the data runs from after the '_' marker to the last </AppendedData> (or the end).
  std::size_t xml_part() {
    const std::string_view all = buf_;
    const std::size_t app = all.find("<AppendedData");
    if (app == std::string_view::npos) return all.size();
    const std::size_t gt = all.find('>', app);
    if (gt == std::string_view::npos) fail_file(file_, "unterminated <AppendedData> tag");
    const std::size_t us = all.find('_', gt + 1);
    if (us == std::string_view::npos) fail_file(file_, "AppendedData has no '_' marker");
    for (std::size_t i = gt + 1; i < us; ++i)
      if (!xml_space(all[i])) fail_file(file_, "junk before the AppendedData '_' marker");
    std::size_t end = all.rfind("</AppendedData>");
    if (end == std::string_view::npos || end < us + 1) end = all.size();
    info_.appended = all.substr(us + 1, end - us - 1);
    info_.have_appended = true;
    return gt + 1;
  }

  // The XML part of a file with appended data ends inside <VTKFile><AppendedData ...>: the one
  // parse error that is expected.
  bool ends_in_appended_data(const pugi::xml_parse_result& r, pugi::xml_node root) const {
    return info_.have_appended && r.status == pugi::status_end_element_mismatch && at_end(r) &&
           is_element(root.last_child(), "AppendedData");
  }

  // pugixml places an error at the end of the input on its last byte or after it.
  bool at_end(const pugi::xml_parse_result& r) const {
    return static_cast<std::size_t>(r.offset) + 1 >= xml_end_;
  }

  // Newlines before each '<' of the XML part and before its end, counted in one pass before
  // parsing: in place, pugixml overwrites the byte after each tag or attribute name with '\0',
  // and that byte may be a line break.
  void index_lines() {
    const char* xml = buf_.data();
    std::size_t newlines = 0, from = 0;
    for (;;) {
      const void* lt = std::memchr(xml + from, '<', xml_end_ - from);
      const std::size_t to = lt ? static_cast<const char*>(lt) - xml : xml_end_;
      newlines += count_newlines(xml + from, xml + to);
      marks_.push_back({to, newlines});
      if (to == xml_end_) return;
      from = to + 1;
    }
  }

  // The 1-based line of a pugixml offset: from the first mark at or after offset - 1, counting
  // back over bytes pugixml leaves alone (a node's text, an element's '<', the input after
  // the point where parsing stopped).
  std::size_t line_at(std::ptrdiff_t offset) const {
    const std::size_t o =
        std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(offset, 0)), xml_end_);
    auto m = std::lower_bound(marks_.begin(), marks_.end(), o == 0 ? 0 : o - 1,
                              [](const Mark& k, std::size_t p) { return k.pos < p; });
    const char* xml = buf_.data();
    const std::size_t back = m->pos > o ? count_newlines(xml + o, xml + m->pos) : 0;
    return 1 + m->newlines - back;
  }
  [[noreturn]] void fail_at(pugi::xml_node n, std::string_view msg) const {
    fail_line(file_, line_at(n.offset_debug()), msg);
  }
  [[noreturn]] void fail_xml(const pugi::xml_parse_result& r) const {
    fail_line(file_, line_at(r.offset), xml_error_message(r.status, at_end(r), r.description()));
  }

  // The <VTKFile> element: the first element of the file.
  void header(pugi::xml_node root) {
    if (!is_element(root, "VTKFile")) fail_at(root, "not a VTK XML file: expected <VTKFile>");
    std::string_view type = attr(root, "type");
    if (type != "UnstructuredGrid")
      fail_at(root, "VTK file type '" + printable(type) + "' is not UnstructuredGrid");
    std::string_view bo = attr(root, "byte_order");
    if (bo == "BigEndian")
      info_.little_endian = false;
    else if (!bo.empty() && bo != "LittleEndian")
      fail_at(root, "unknown byte_order '" + printable(bo) + "'");
    std::string_view ht = attr(root, "header_type");
    if (ht == "UInt64")
      info_.header_size = 8;
    else if (!ht.empty() && ht != "UInt32")
      fail_at(root, "header_type '" + printable(ht) + "' not supported");
    std::string_view comp = attr(root, "compressor");
    if (comp == "vtkZLibDataCompressor")
      info_.zlib = true;
    else if (!comp.empty())
      fail_at(root, "compressor '" + printable(comp) + "' not supported");
  }

  // One element, in document order; false: do not look inside (a DataArray's content is data).
  bool visit(pugi::xml_node n) {
    const std::string_view name = n.name();
    if (name == "Piece") {
      if (++pieces_ > 1) fail_at(n, "more than one Piece is not supported");
      npoints_ = attr_count(n, "NumberOfPoints");
      ncells_ = attr_count(n, "NumberOfCells");
      piece_ = n;
    } else if (name == "AppendedData") {
      std::string_view enc = attr(n, "encoding");
      if (enc == "base64")
        info_.appended_raw = false;
      else if (enc != "raw" && !enc.empty())
        fail_at(n, "AppendedData encoding '" + printable(enc) + "' not supported");
    } else if (name == "DataArray") {
      add_array(n);
      return false;
    }
    return true;
  }

  void add_array(pugi::xml_node n) {
    auto data_array = [](pugi::xml_node c) { return is_element(c, "DataArray"); };
    if (pugi::xml_node inner = n.find_node(data_array))
      fail_at(inner, "DataArray inside a DataArray");
    ArrayInfo a{n, section_of(n), {}, n.offset_debug(), 0};
    a.text_offset = a.offset;
    for (pugi::xml_node c = n.first_child(); c; c = c.next_sibling()) {
      if (c.type() != pugi::node_pcdata && c.type() != pugi::node_cdata) continue;
      if (a.texts.empty()) a.text_offset = c.offset_debug();
      a.texts.emplace_back(c.value());
    }
    arrays_.push_back(std::move(a));
  }

  // A DataArray's section: its nearest Points, Cells, PointData, CellData or FieldData ancestor
  // below its Piece ("" if none); "other" outside any Piece.
  static std::string_view section_of(pugi::xml_node n) {
    std::string_view section;
    for (pugi::xml_node p = n.parent(); p; p = p.parent()) {
      const std::string_view pn = p.name();
      if (pn == "Piece") return section;
      if (section.empty() && (pn == "Points" || pn == "Cells" || pn == "PointData" ||
                              pn == "CellData" || pn == "FieldData"))
        section = pn;
    }
    return "other";
  }

  std::int64_t attr_count(pugi::xml_node n, const char* name) const {
    std::string_view v = attr(n, name);
    std::int64_t x = 0;
    if (parse_int64(v, x) != NumStatus::ok || x < 0 || x > kMaxCount)
      fail_at(n, "invalid " + std::string(name) + " '" + printable(v) + "'");
    return x;
  }

  const ArrayInfo* find(std::string_view section, std::string_view name, bool first) const {
    for (const ArrayInfo& a : arrays_)
      if (a.section == section && (first || attr(a.node, "Name") == name)) return &a;
    return nullptr;
  }

  [[noreturn]] void fail_array(const ArrayInfo& a, std::string_view msg) const {
    std::string_view n = attr(a.node, "Name");
    fail_line(file_, line_at(a.offset),
              "DataArray '" + printable(n.empty() ? std::string_view("?") : n) +
                  "': " + std::string(msg));
  }

  // The line of text[at], text being a's (joined) text.
  std::size_t text_line(const ArrayInfo& a, std::string_view text, std::size_t at) const {
    return line_at(a.text_offset) + count_newlines(text.data(), text.data() + at);
  }

  // The array's text: a view of the file when it is one piece, else joined into holder.
  std::string_view joined_text(const ArrayInfo& a, std::string& holder) const {
    if (a.texts.size() == 1) return a.texts[0];
    for (std::string_view t : a.texts) holder += t;
    return holder;
  }

  // Decodes a binary array (after base64 or raw), exactly nbytes of data, and hands it to
  // sink(bytes, offset) piece by piece, in order; each piece holds whole values of es
  // bytes. (In pieces, so that a large array costs no copy of its own size.)
  template <class Sink>
  void decode_binary(const ArrayInfo& a, Bytes& src, std::size_t nbytes, std::size_t es,
                     Sink&& sink) const {
    const std::size_t hs = info_.header_size;
    std::string err;
    std::string_view pre;
    auto need = [&](std::size_t from, std::size_t n) {
      if (!src.window(from, n, pre, err)) fail_array(a, err);
    };
    auto word = [&](std::size_t i) {
      return read_uint(pre.data() + i * hs, hs, info_.little_endian);
    };
    if (!info_.zlib) {
      need(0, hs);
      std::uint64_t n = word(0);
      if (n != nbytes)
        fail_array(a, "holds " + std::to_string(n) + " bytes, expected " + std::to_string(nbytes));
      // Before the caller allocates for the values: the text is long enough to hold them.
      if (!src.may_hold(hs + nbytes)) fail_array(a, "binary data truncated");
      constexpr std::size_t kPiece = std::size_t{1} << 16;  // a multiple of every es
      for (std::size_t done = 0; done < nbytes; done += kPiece) {
        need(hs + done, std::min(kPiece, nbytes - done));
        sink(pre, done);
      }
      return;
    }
    need(0, 3 * hs);
    std::uint64_t nb = word(0), bs = word(1), last = word(2);
    if (nb > (std::uint64_t(1) << 32) || bs > (std::uint64_t(1) << 32) || last > bs)
      fail_array(a, "invalid compression header");
    std::uint64_t total = nb == 0 ? 0 : (nb - 1) * bs + (last == 0 ? bs : last);
    if (total != nbytes)
      fail_array(a,
                 "holds " + std::to_string(total) + " bytes, expected " + std::to_string(nbytes));
    std::size_t hlen = static_cast<std::size_t>((3 + nb) * hs);
    need(0, hlen);
    std::vector<std::uint64_t> cs(static_cast<std::size_t>(nb));
    std::uint64_t csum = 0;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      cs[i] = word(3 + i);
      if (cs[i] > (std::uint64_t(1) << 32)) fail_array(a, "invalid compressed block size");
      csum += cs[i];
    }
    // Deflate expands at most 1032:1: reject a header that claims more before allocating it.
    for (std::size_t i = 0; i < cs.size(); ++i) {
      std::uint64_t want = (i + 1 == cs.size()) ? nbytes - i * bs : bs;
      if (want > 1032 * cs[i] + 64)
        fail_array(a, "zlib block " + std::to_string(i) + " claims " + std::to_string(want) +
                          " bytes from " + std::to_string(cs[i]) + " compressed bytes");
    }
    need(hlen, static_cast<std::size_t>(csum));
    // Block by block, unless a block would end inside a value: then all at once.
    const bool by_block = bs % es == 0;
    std::string out(
        by_block ? static_cast<std::size_t>(std::min<std::uint64_t>(bs, nbytes)) : nbytes, '\0');
    std::size_t in_off = 0, out_off = 0;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      std::size_t want = (i + 1 == cs.size()) ? static_cast<std::size_t>(nbytes - out_off)
                                              : static_cast<std::size_t>(bs);
      uLongf dest_len = static_cast<uLongf>(want);
      char* dest = out.data() + (by_block ? 0 : out_off);
      int rc = ::uncompress(reinterpret_cast<Bytef*>(dest), &dest_len,
                            reinterpret_cast<const Bytef*>(pre.data() + in_off),
                            static_cast<uLong>(cs[i]));
      if (rc != Z_OK || dest_len != want)
        fail_array(a, "zlib block " + std::to_string(i) + " does not decompress");
      if (by_block) sink(std::string_view(out.data(), want), out_off);
      in_off += static_cast<std::size_t>(cs[i]);
      out_off += want;
    }
    if (!by_block) sink(std::string_view(out), 0);
  }

  // An array of count values, as doubles or integers (ints out of int64: -1).
  template <class T>
  std::vector<T> values(const ArrayInfo& a, std::size_t count) const {
    std::vector<T> out;
    each_value<T>(
        a, count, [&](std::size_t n) { out.reserve(n); },
        [&](std::size_t, T v) { out.push_back(v); });
    return out;
  }

  // Reads an array of count values, as doubles or integers (ints out of int64: -1), and hands
  // them to put(i, value) for i = 0, 1, ..., count - 1, in order. Before the first value,
  // start(n) is told how many values the text surely holds (at most count): room to reserve.
  // (build() checks connectivity value by value, so that it is never held as int64.)
  template <class T, class Start, class Put>
  void each_value(const ArrayInfo& a, std::size_t count, Start&& start, Put&& put) const {
    DType dt = dtype_of(attr(a.node, "type"));
    if (dt == DType::bad) fail_array(a, "unknown type '" + printable(attr(a.node, "type")) + "'");
    std::string_view fmt = attr(a.node, "format");
    if (fmt == "ascii") {
      std::string holder;
      std::string_view text = joined_text(a, holder);
      start(std::min(count, text.size() / 2 + 1));
      std::size_t p = 0, done = 0;
      for (; done < count; ++done) {
        while (p < text.size() && xml_space(text[p])) ++p;
        if (p >= text.size())
          fail_array(
              a, "holds " + std::to_string(done) + " values, expected " + std::to_string(count));
        std::size_t s = p;
        while (p < text.size() && !xml_space(text[p])) ++p;
        std::string_view tok(text.data() + s, p - s);
        if constexpr (std::is_same_v<T, double>) {
          double v = 0;
          NumStatus st = parse_double(tok, v);
          if (st == NumStatus::not_finite)
            fail_line(file_, text_line(a, text, s),
                      "NaN or infinite value '" + printable(tok) + "'");
          if (st != NumStatus::ok)
            fail_line(file_, text_line(a, text, s), "invalid number '" + printable(tok) + "'");
          put(done, v);
        } else {
          std::int64_t v = 0;
          if (parse_int64(tok, v) != NumStatus::ok)
            fail_line(file_, text_line(a, text, s), "invalid integer '" + printable(tok) + "'");
          put(done, v);
        }
      }
      while (p < text.size() && xml_space(text[p])) ++p;
      if (p < text.size())
        fail_array(a, "holds more than the expected " + std::to_string(count) + " values");
      return;
    }
    const std::size_t es = size_of(dt);
    if (count > (std::size_t(1) << 40) / es) fail_array(a, "too large");
    const std::size_t nbytes = count * es;
    const bool le = info_.little_endian;
    bool started = false;
    auto sink = [&](std::string_view bytes, std::size_t offset) {
      if (!started) start(count), started = true;  // the data is there: see decode_binary
      const std::size_t first = offset / es;
      for (std::size_t k = 0; k < bytes.size() / es; ++k) {
        const std::size_t i = first + k;
        const char* p = bytes.data() + k * es;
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
          if (!std::isfinite(v))
            fail_array(a, "NaN or infinite value at index " + std::to_string(i));
        put(i, v);
      }
    };
    if (fmt == "binary") {
      std::string holder;
      B64Stream b64(joined_text(a, holder));
      Bytes src(&b64);
      decode_binary(a, src, nbytes, es, sink);
    } else if (fmt == "appended") {
      if (!info_.have_appended) fail_array(a, "format appended but no AppendedData");
      std::int64_t off = 0;
      if (parse_int64(attr(a.node, "offset"), off) != NumStatus::ok || off < 0 ||
          static_cast<std::uint64_t>(off) > info_.appended.size())
        fail_array(a, "invalid offset '" + printable(attr(a.node, "offset")) + "'");
      std::string_view rest = info_.appended.substr(static_cast<std::size_t>(off));
      if (info_.appended_raw) {
        Bytes src(rest);
        decode_binary(a, src, nbytes, es, sink);
      } else {
        B64Stream b64(rest);
        Bytes src(&b64);
        decode_binary(a, src, nbytes, es, sink);
      }
    } else {
      fail_array(a, "unknown format '" + printable(fmt) + "'");
    }
  }

  std::int64_t components(const ArrayInfo& a) const {
    std::string_view c = attr(a.node, "NumberOfComponents");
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
    if (!pts) fail_at(piece_, "Piece has no Points DataArray");
    if (components(*pts) != 3) fail_array(*pts, "Points must have 3 components");
    std::vector<double> xyz = values<double>(*pts, 3 * np);

    const ArrayInfo* conn = find("Cells", "connectivity", false);
    const ArrayInfo* offs = find("Cells", "offsets", false);
    const ArrayInfo* types = find("Cells", "types", false);
    if (!conn || !offs || !types)
      fail_at(piece_, "Cells need connectivity, offsets and types DataArrays");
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

    auto bad = [&](std::size_t c, const std::string& msg) {
      fail_file(file_, "element " + std::to_string(c) + ": " + msg);
    };
    // The cells' shapes first, then their vertex ids, all checked and stored one by one as
    // they are decoded. Nothing is held as int64: of a cell, its number of vertices (the
    // difference of two offsets) and its type; the connectivity goes straight into the
    // tets and triangles (on a large mesh these copies were the largest allocations of
    // reading, and the connectivity's of the whole run).
    std::vector<std::uint32_t> size(nc);
    std::int64_t nconn = 0;  // the last offset, so far
    each_value<std::int64_t>(
        *offs, nc, [](std::size_t) {},
        [&](std::size_t c, std::int64_t end) {
          if (end < nconn || end - nconn > std::numeric_limits<std::uint32_t>::max())
            bad(c, "invalid offset " + std::to_string(end));
          size[c] = static_cast<std::uint32_t>(end - nconn);
          nconn = end;
        });
    if (nconn > 16 * kMaxCount) fail_array(*offs, "invalid last offset " + std::to_string(nconn));
    std::vector<std::uint8_t> type(nc);
    each_value<std::int64_t>(
        *types, nc, [](std::size_t) {},
        [&](std::size_t c, std::int64_t t) {
          if (t != 10 && t != 5 && (t < 1 || t > 4))
            bad(c, "cell type " + std::to_string(t) +
                       " not supported (5 triangle, 10 tetrahedron; 1-4 skipped)");
          type[c] = static_cast<std::uint8_t>(t);
        });
    std::size_t ntets = 0, ntris = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      if (type[c] == 10) {
        if (size[c] != 4) bad(c, "tetrahedron with " + std::to_string(size[c]) + " vertices");
        ++ntets;
      } else if (type[c] == 5) {
        if (size[c] != 3) bad(c, "triangle with " + std::to_string(size[c]) + " vertices");
        ++ntris;
      }
    }
    std::vector<std::int32_t> tris, tets;
    tets.reserve(4 * ntets);
    tris.reserve(3 * ntris);
    // Cells are named by their index in the file (as ParaView numbers them); when every cell
    // is kept, that is its place in the mesh and the names are not stored.
    CellNames names;
    const bool named = ntets != nc && ntris != nc;
    if (named) names.tets.reserve(ntets), names.tris.reserve(ntris);
    // The cell of connectivity entry j: begin <= j < end, its entries.
    std::size_t c = 0;
    std::int64_t begin = 0, end = nc ? size[0] : 0;
    each_value<std::int64_t>(
        *conn, static_cast<std::size_t>(nconn), [](std::size_t) {},
        [&](std::size_t j, std::int64_t id) {
          const auto at = static_cast<std::int64_t>(j);
          while (end <= at) begin = end, end += size[++c];
          std::vector<std::int32_t>* out = type[c] == 10 ? &tets : type[c] == 5 ? &tris : nullptr;
          if (!out) return;
          if (named && at == begin)
            (out == &tets ? names.tets : names.tris).push_back(static_cast<std::int64_t>(c));
          if (id < 0 || id >= npoints_)
            bad(c, "vertex id " + std::to_string(id) + " out of range [0, " +
                       std::to_string(npoints_ - 1) + "]");
          out->push_back(static_cast<std::int32_t>(id));
        });
    return finish_mesh(file_, std::move(xyz), std::move(mat), std::move(tris), std::move(tets),
                       std::move(names));
  }

  const std::string& file_;
  std::string& buf_;  // parsed in place: doc_'s names, values and arrays_' texts point into it
  std::size_t xml_end_ = 0;  // the XML part is buf_[0, xml_end_)
  struct Mark {
    std::size_t pos, newlines;  // a '<' (or xml_end_) and the newlines before it
  };
  std::vector<Mark> marks_;
  FileInfo info_;
  pugi::xml_document doc_;
  std::vector<ArrayInfo> arrays_;
  int pieces_ = 0;
  std::int64_t npoints_ = 0, ncells_ = 0;
  pugi::xml_node piece_;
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

template <class T>
void raw_append(std::string& raw, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (checked below)
  raw.append(b, sizeof(T));
}

// Base64 of a byte stream given piece by piece: the bytes gather in a buffer whose size is
// a multiple of 3, so each full buffer encodes to whole base64 groups; finish() encodes the
// rest with its padding. The text is the same as the base64 of all the bytes at once.
class Base64Stream {
 public:
  explicit Base64Stream(TextSink& out) : out_(out) {}
  void put(const unsigned char* p, std::size_t n) {
    while (n > 0) {
      const std::size_t take = std::min(n, sizeof pending_ - size_);
      std::memcpy(pending_ + size_, p, take);
      size_ += take;
      p += take;
      n -= take;
      if (size_ == sizeof pending_) emit();
    }
  }
  void finish() { emit(); }

 private:
  void emit() {
    append_base64(out_.buf, pending_, size_);
    size_ = 0;
    out_.maybe_drain();
  }
  TextSink& out_;
  unsigned char pending_[3 * 4096];  // a multiple of 3
  std::size_t size_ = 0;
};

// The content of a zlib-compressed binary DataArray of n values: the block header, then
// the compressed blocks, each base64-encoded as one text. The values are laid out and
// compressed one block at a time, so no copy of the whole array is made; only the
// compressed blocks are kept until the header (which lists their sizes) is written.
template <class T, class F>
void append_zlib(TextSink& out, std::size_t n, F value) {
  const std::size_t bs = 32768;  // a multiple of every sizeof(T)
  const std::size_t total = n * sizeof(T);
  const std::size_t nb = (total + bs - 1) / bs;
  std::string header, body, block;
  put_u64(header, nb);
  put_u64(header, bs);
  put_u64(header, nb == 0 ? 0 : total - (nb - 1) * bs);
  std::vector<unsigned char> tmp(compressBound(bs));
  block.reserve(bs);
  std::size_t i = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    block.clear();
    const std::size_t want = std::min(bs, total - b * bs);
    while (block.size() < want) raw_append<T>(block, value(i++));
    uLongf len = static_cast<uLongf>(tmp.size());
    int rc = ::compress2(tmp.data(), &len, reinterpret_cast<const Bytef*>(block.data()),
                         static_cast<uLong>(want), Z_DEFAULT_COMPRESSION);
    if (rc != Z_OK) throw IoError("zlib compression failed");
    put_u64(header, len);
    body.append(reinterpret_cast<const char*>(tmp.data()), len);
  }
  Base64Stream head(out);
  head.put(reinterpret_cast<const unsigned char*>(header.data()), header.size());
  head.finish();
  Base64Stream data(out);
  data.put(reinterpret_cast<const unsigned char*>(body.data()), body.size());
  data.finish();
}

// One DataArray element. values() yields the ith value as double, int64 or uint8.
template <class T, class F>
void data_array(TextSink& out, const char* type, const char* name, int comps, std::size_t n,
                VtuEncoding enc, F value) {
  std::string& s = out.buf;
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
      if (i % per_line == per_line - 1 || i + 1 == n) {
        s += '\n';
        out.maybe_drain();
      }
    }
  } else if (enc == VtuEncoding::base64) {
    // The UInt64 byte count, then the values, as one base64 text, streamed.
    s += "          ";
    Base64Stream b64(out);
    unsigned char bytes[8];
    const std::uint64_t size = n * sizeof(T);
    for (int i = 0; i < 8; ++i) bytes[i] = static_cast<unsigned char>((size >> (8 * i)) & 0xff);
    b64.put(bytes, 8);
    for (std::size_t i = 0; i < n; ++i) {
      const T v = value(i);
      std::memcpy(bytes, &v, sizeof(T));  // little-endian hosts only (checked by write_vtu)
      b64.put(bytes, sizeof(T));
    }
    b64.finish();
    out.buf += '\n';
  } else {
    s += "          ";
    append_zlib<T>(out, n, value);
    out.buf += '\n';
  }
  out.buf += "        </DataArray>\n";
  out.maybe_drain();
}

}  // namespace

RawMesh read_vtu(const std::string& file, std::string& buf) {
  return VtuReader(file, buf).read();
}

void write_vtu(const RawMesh& m, VtuEncoding enc, TextSink& out) {
  static_assert(sizeof(double) == 8);
  {
    const std::uint32_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    if (b != 1) throw IoError("vtu writing needs a little-endian host");
  }
  const std::size_t nv = m.num_vertices(), nc = m.num_cells();
  const int d = m.dim, k = m.dim + 1;
  std::string& s = out.buf;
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
        data_array<std::int64_t>(out, "Int64", f.name.c_str(), f.components, n, enc,
                                 [&](std::size_t i) { return std::int64_t(f.values[i]); });
      else
        data_array<double>(out, "Float64", f.name.c_str(), f.components, n, enc,
                           [&](std::size_t i) { return f.values[i]; });
    }
  };
  if (!m.material.empty() || !m.point_fields.empty()) {
    s += "      <PointData>\n";
    if (!m.material.empty())
      data_array<double>(out, "Float64", "material", 3, 3 * nv, enc, coord(m.material));
    fields(m.point_fields);
    s += "      </PointData>\n";
  }
  if (!m.cell_fields.empty()) {
    s += "      <CellData>\n";
    fields(m.cell_fields);
    s += "      </CellData>\n";
  }
  s += "      <Points>\n";
  data_array<double>(out, "Float64", "Points", 3, 3 * nv, enc, coord(m.world));
  s += "      </Points>\n      <Cells>\n";
  data_array<std::int64_t>(out, "Int64", "connectivity", 1, m.cells.size(), enc,
                           [&](std::size_t i) { return std::int64_t{m.cells[i]}; });
  data_array<std::int64_t>(out, "Int64", "offsets", 1, nc, enc,
                           [&](std::size_t i) { return static_cast<std::int64_t>((i + 1) * k); });
  const std::uint8_t type = d == 3 ? 10 : 5;
  data_array<std::uint8_t>(out, "UInt8", "types", 1, nc, enc, [&](std::size_t) { return type; });
  s += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

}  // namespace revmesh::io::detail
