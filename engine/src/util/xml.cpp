#include "util/xml.h"

#include <cctype>

#include "util/text.h"

namespace vkvol::util {

const std::string* XmlElement::attribute(const std::string& key) const {
  const auto it = attributes.find(key);
  return it == attributes.end() ? nullptr : &it->second;
}

const XmlElement* XmlElement::child(const std::string& child_name) const {
  for (const XmlElement& c : children)
    if (c.name == child_name) return &c;
  return nullptr;
}

namespace {

class Reader {
 public:
  Reader(std::string_view text, const std::string& path, const XmlOptions& options)
      : text_(text), path_(path), options_(options) {}

  Result<XmlElement> document(std::optional<std::uint64_t>* stopped_at) {
    skip_prolog();
    XmlElement root;
    VKVOL_TRY(element(root, 0));
    if (stopped_at) *stopped_at = stopped_at_;
    return root;
  }

 private:
  Error fail(const std::string& what) const {
    return make_error(ErrorCode::Parse, printable(path_) + ": invalid " + options_.kind + ": " + what + " (at byte " +
                                            std::to_string(at_) + ")");
  }
  bool starts(std::string_view s) const { return text_.substr(at_, s.size()) == s; }
  void skip_space() {
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r'))
      ++at_;
  }
  // <?xml ...?>, <!DOCTYPE ...>, comments and white space before the document element.
  void skip_prolog() {
    for (;;) {
      skip_space();
      if (starts("<?")) {
        const std::size_t end = text_.find("?>", at_);
        at_ = end == std::string_view::npos ? text_.size() : end + 2;
      } else if (starts("<!--")) {
        const std::size_t end = text_.find("-->", at_);
        at_ = end == std::string_view::npos ? text_.size() : end + 3;
      } else if (starts("<!")) {
        const std::size_t end = text_.find('>', at_);
        at_ = end == std::string_view::npos ? text_.size() : end + 1;
      } else {
        return;
      }
    }
  }
  std::string name() {
    const std::size_t b = at_;
    while (at_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[at_])) || text_[at_] == '_' ||
                                  text_[at_] == ':' || text_[at_] == '-' || text_[at_] == '.'))
      ++at_;
    return std::string(text_.substr(b, at_ - b));
  }
  // Character data with &lt; &gt; &amp; &quot; &apos; decoded (others are left as written).
  static std::string decoded(std::string_view raw) {
    if (raw.find('&') == std::string_view::npos) return std::string(raw);
    static const std::pair<std::string_view, char> kEntities[] = {
        {"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}, {"&quot;", '"'}, {"&apos;", '\''}};
    std::string out;
    for (std::size_t i = 0; i < raw.size();) {
      bool replaced = false;
      for (const auto& [entity, c] : kEntities)
        if (raw.substr(i, entity.size()) == entity) {
          out += c;
          i += entity.size();
          replaced = true;
          break;
        }
      if (!replaced) out += raw[i++];
    }
    return out;
  }

  Result<void> element(XmlElement& e, int depth) {
    if (depth > options_.max_depth) return fail("elements nested too deep");
    if (!starts("<")) return fail("expected an element");
    ++at_;
    e.name = name();
    if (e.name.empty()) return fail("an element without a name");
    for (;;) {  // attributes
      skip_space();
      if (starts("/>")) {
        at_ += 2;
        return {};
      }
      if (starts(">")) {
        ++at_;
        break;
      }
      const std::string key = name();
      skip_space();
      if (key.empty() || !starts("=")) return fail("a malformed attribute in <" + printable(e.name) + ">");
      ++at_;
      skip_space();
      if (at_ >= text_.size() || (text_[at_] != '"' && text_[at_] != '\'')) return fail("an unquoted attribute");
      const char quote = text_[at_++];
      const std::size_t end = text_.find(quote, at_);
      if (end == std::string_view::npos) return fail("an unterminated attribute");
      if (!e.attributes.emplace(key, decoded(text_.substr(at_, end - at_))).second)
        return fail("attribute " + printable(key) + " given twice");
      at_ = end + 1;
    }
    if (!options_.stop_at.empty() && e.name == options_.stop_at) {
      stopped_at_ = at_;
      return {};
    }
    for (;;) {  // content
      const std::size_t lt = text_.find('<', at_);
      if (lt == std::string_view::npos) return fail("<" + printable(e.name) + "> is not closed");
      e.text.append(decoded(text_.substr(at_, lt - at_)));
      at_ = lt;
      if (starts("</")) {
        at_ += 2;
        if (name() != e.name) return fail("mismatched closing tag for <" + printable(e.name) + ">");
        skip_space();
        if (!starts(">")) return fail("a malformed closing tag");
        ++at_;
        return {};
      }
      if (starts("<!--")) {
        const std::size_t end = text_.find("-->", at_);
        if (end == std::string_view::npos) return fail("an unterminated comment");
        at_ = end + 3;
        continue;
      }
      e.children.emplace_back();
      VKVOL_TRY(element(e.children.back(), depth + 1));
      if (stopped_at_) return {};
    }
  }

  std::string_view text_;
  const std::string& path_;
  const XmlOptions& options_;
  std::size_t at_ = 0;
  std::optional<std::uint64_t> stopped_at_;
};

}  // namespace

Result<XmlElement> parse_xml(std::string_view text, const std::string& path, const XmlOptions& options,
                             std::optional<std::uint64_t>* stopped_at) {
  return Reader(text, path, options).document(stopped_at);
}

}  // namespace vkvol::util
