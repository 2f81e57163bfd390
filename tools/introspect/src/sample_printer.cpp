#include "tabv/introspect/sample_printer.hpp"

// Order matters: ddsi_typelib.h needs the QoS types of ddsi_xqos.h when compiled as C++.
// clang-format off
#include <dds/ddsi/ddsi_xqos.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/ddsi_typelib.h>
#include <dds/ddsi/ddsi_xt_typeinfo.h>
#include <dds/ddsi/ddsi_xt_typemap.h>
// clang-format on

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "tabv/runtime/error.hpp"
#include "type_tree.hpp"

namespace tabv::introspect {

namespace {

using TypeId = DDS_XTypes_TypeIdentifier;
using TypeObj = DDS_XTypes_CompleteTypeObject;
using Hash = std::array<uint8_t, sizeof(DDS_XTypes_EquivalenceHash)>;

std::string hex(uint64_t v) {
  std::ostringstream os;
  os << "0x" << std::hex << v;
  return os.str();
}

using Node = SamplePrinter::Node;
using NodePtr = std::shared_ptr<Node>;

bool is_scalar(Kind k) { return k != Kind::kStruct && k != Kind::kSequence && k != Kind::kArray; }

NodePtr make_node(Kind kind, std::size_t size) {
  auto n = std::make_shared<Node>();
  n->kind = kind;
  n->size = size;
  n->is_inline = is_scalar(kind);
  return n;
}

/// Builds the Node tree for one descriptor: walks the serializer ops (layout) together with the
/// complete TypeObjects of the descriptor's type mapping (names).
class Builder {
 public:
  explicit Builder(const dds_topic_descriptor_t& desc) : type_name_(desc.m_typename) {
    if ((desc.m_flagset & DDS_TOPIC_XTYPES_METADATA) == 0 || desc.type_mapping.sz == 0 ||
        desc.type_information.sz == 0) {
      throw Error("type " + type_name_ +
                  ": the topic descriptor carries no XTypes type information (types generated with "
                  "idlc -t / NO_TYPE_INFO cannot be printed by field)");
    }
    ddsi_sertype_cdr_data_t map_ser{desc.type_mapping.sz, desc.type_mapping.data};
    ddsi_sertype_cdr_data_t info_ser{desc.type_information.sz, desc.type_information.data};
    map_ = ddsi_typemap_deser(&map_ser);
    info_ = ddsi_typeinfo_deser(&info_ser);
    if (map_ == nullptr || info_ == nullptr) {
      throw Error("type " + type_name_ + ": cannot parse the XTypes type information of the descriptor");
    }
    // struct ddsi_typemap is { DDS_XTypes_TypeMapping x; } (ddsi_xt_impl.h, not C++-clean).
    const auto* mapping = reinterpret_cast<const DDS_XTypes_TypeMapping*>(map_);
    const auto& pairs = mapping->identifier_object_pair_complete;
    for (uint32_t i = 0; i < pairs._length; ++i) {
      const auto& pair = pairs._buffer[i];
      if (pair.type_identifier._d != DDS_XTypes_EK_COMPLETE || pair.type_object._d != DDS_XTypes_EK_COMPLETE) {
        continue;
      }
      Hash h;
      std::memcpy(h.data(), pair.type_identifier._u.equivalence_hash, h.size());
      by_hash_[h] = &pair.type_object._u.complete;
    }
  }

  ~Builder() {
    if (map_ != nullptr) {
      ddsi_typemap_fini(map_);
      dds_free(map_);
    }
    if (info_ != nullptr) {
      ddsi_typeinfo_fini(info_);
      dds_free(info_);
    }
  }
  Builder(const Builder&) = delete;
  Builder& operator=(const Builder&) = delete;

  NodePtr build_root(const uint32_t* ops, uint32_t size) {
    const auto* top = reinterpret_cast<const TypeId*>(ddsi_typeinfo_complete_typeid(info_));
    if (top == nullptr || top->_d != DDS_XTypes_EK_COMPLETE) {
      throw Error("type " + type_name_ + ": the type information has no complete type identifier");
    }
    NodePtr root = build_struct(ops, *top, type_name_);
    root->size = size;
    return root;
  }

 private:
  const TypeObj* find(const TypeId& t) const {
    if (t._d != DDS_XTypes_EK_COMPLETE) return nullptr;
    Hash h;
    std::memcpy(h.data(), t._u.equivalence_hash, h.size());
    auto it = by_hash_.find(h);
    return it == by_hash_.end() ? nullptr : it->second;
  }

  /// Follows typedefs (TK_ALIAS) to the type they name.
  const TypeId& strip_alias(const TypeId& tid, const std::string& path) const {
    const TypeId* t = &tid;
    for (int depth = 0; depth < 32; ++depth) {
      const TypeObj* o = find(*t);
      if (o == nullptr || o->_d != DDS_XTypes_TK_ALIAS) return *t;
      t = &o->_u.alias_type.body.common.related_type;
    }
    throw Error(path + ": typedef chain too long");
  }

  const TypeObj& require(const TypeId& tid, uint8_t kind, const char* what, const std::string& path) const {
    const TypeId& t = strip_alias(tid, path);
    const TypeObj* o = find(t);
    if (o == nullptr) {
      throw Error(path + ": the type information lacks the " + what + " type object");
    }
    if (o->_d == DDS_XTypes_TK_UNION && kind != DDS_XTypes_TK_UNION) throw Error(path + ": unions are not supported");
    if (o->_d != kind) {
      throw Error(path + ": the type information has another kind of type where the layout has " + what);
    }
    return *o;
  }

  /// Element type of a sequence or array type identifier.
  const TypeId& element_of(const TypeId& tid, const std::string& path) const {
    const TypeId& t = strip_alias(tid, path);
    switch (t._d) {
      case DDS_XTypes_TI_PLAIN_SEQUENCE_SMALL:
        return *t._u.seq_sdefn.element_identifier;
      case DDS_XTypes_TI_PLAIN_SEQUENCE_LARGE:
        return *t._u.seq_ldefn.element_identifier;
      case DDS_XTypes_TI_PLAIN_ARRAY_SMALL:
        return *t._u.array_sdefn.element_identifier;
      case DDS_XTypes_TI_PLAIN_ARRAY_LARGE:
        return *t._u.array_ldefn.element_identifier;
      default:
        break;
    }
    if (const TypeObj* o = find(t)) {
      if (o->_d == DDS_XTypes_TK_SEQUENCE) return o->_u.sequence_type.element.common.type;
      if (o->_d == DDS_XTypes_TK_ARRAY) return o->_u.array_type.element.common.type;
    }
    throw Error(path + ": the type information does not describe a sequence or array here");
  }

  /// The declared dimensions of an array type ([2][3] -> {2, 3}); {length} when the type
  /// information does not give them (the serializer's instructions keep only the product).
  std::vector<std::size_t> array_dims(const TypeId& tid, std::size_t length, const std::string& path) const {
    const TypeId& t = strip_alias(tid, path);
    std::vector<std::size_t> d;
    if (t._d == DDS_XTypes_TI_PLAIN_ARRAY_SMALL) {
      const DDS_XTypes_SBoundSeq& b = t._u.array_sdefn.array_bound_seq;
      for (uint32_t i = 0; i < b._length; ++i) d.push_back(b._buffer[i]);
    } else if (t._d == DDS_XTypes_TI_PLAIN_ARRAY_LARGE) {
      const DDS_XTypes_LBoundSeq& b = t._u.array_ldefn.array_bound_seq;
      for (uint32_t i = 0; i < b._length; ++i) d.push_back(b._buffer[i]);
    } else if (const TypeObj* o = find(t); o != nullptr && o->_d == DDS_XTypes_TK_ARRAY) {
      const DDS_XTypes_LBoundSeq& b = o->_u.array_type.header.common.bound_seq;
      for (uint32_t i = 0; i < b._length; ++i) d.push_back(b._buffer[i]);
    }
    std::size_t product = d.empty() ? 0 : 1;
    for (std::size_t n : d) product *= n;
    if (product != length) d = {length};  // not what the instructions say: trust those
    return d;
  }

  NodePtr build_struct(const uint32_t* ops, const TypeId& tid, const std::string& path) {
    if (++depth_ > 64) {
      throw Error(path + ": type nesting deeper than 64 levels (recursive types are not supported)");
    }
    const TypeObj& o = require(tid, DDS_XTypes_TK_STRUCTURE, "struct", path);
    NodePtr node = make_node(Kind::kStruct, 0);
    node->type_name = o._u.struct_type.header.detail.type_name;
    const auto flags = o._u.struct_type.struct_flags;
    node->extensibility = (flags & DDS_XTypes_IS_MUTABLE) != 0      ? "mutable"
                          : (flags & DDS_XTypes_IS_APPENDABLE) != 0 ? "appendable"
                                                                    : "final";
    add_struct_members(*node, ops, o, 0, path);
    --depth_;
    return node;
  }

  /// Members of a struct whose instructions start at `ops`, at `base_offset` within the sample.
  void add_struct_members(Node& node, const uint32_t* ops, const TypeObj& o, std::size_t base_offset,
                          const std::string& path) {
    const auto& st = o._u.struct_type;
    const uint32_t* p = ops;
    if (DDS_OP(*p) == DDS_OP_DLC) ++p;  // appendable: delimiter header only
    if (DDS_OP(*p) == DDS_OP_PLC) {     // mutable: a list of PLM entries
      add_mutable_members(node, p + 1, o, base_offset, path);
      return;
    }
    uint32_t index = 0;
    for (int guard = 0; DDS_OP(*p) != DDS_OP_RTS; ++guard) {
      if (DDS_OP(*p) != DDS_OP_ADR || guard > 100000) {
        throw Error(path + ": unsupported serializer instruction " + hex(*p) +
                    " (unions and recursive types are not supported)");
      }
      if (DDS_OP_TYPE(*p) == DDS_OP_VAL_EXT && (DDS_OP_FLAGS(*p) & DDS_OP_FLAG_BASE) != 0) {
        // Inheritance: the base type's members come first, from its own instructions.
        const TypeObj& base = require(st.header.base_type, DDS_XTypes_TK_STRUCTURE, "base struct", path);
        add_struct_members(node, p + DDS_OP_JUMP(p[2]), base, base_offset + p[1], path);
        p += next_insn(p, path);
        continue;
      }
      if (index >= st.member_seq._length) {
        throw Error(path + ": the serializer instructions have more members than the type information");
      }
      const auto& m = st.member_seq._buffer[index++];
      add_member(node, p, m.detail.name, m.common.member_type_id, base_offset, path);
      p += next_insn(p, path);
    }
    if (index != st.member_seq._length) {
      throw Error(path + ": the type information has more members than the serializer instructions");
    }
  }

  void add_mutable_members(Node& node, const uint32_t* plm, const TypeObj& o, std::size_t base_offset,
                           const std::string& path) {
    const auto& st = o._u.struct_type;
    for (const uint32_t* q = plm; DDS_OP(*q) != DDS_OP_RTS; q += 2) {
      if (DDS_OP(*q) != DDS_OP_PLM) {
        throw Error(path + ": unexpected instruction " + hex(*q) + " in a mutable type");
      }
      const uint32_t* target = q + DDS_OP_ADR_PLM(*q);
      if ((static_cast<uint32_t>(DDS_PLM_FLAGS(*q)) & DDS_OP_FLAG_BASE) != 0) {
        const TypeObj& base = require(st.header.base_type, DDS_XTypes_TK_STRUCTURE, "base struct", path);
        if (DDS_OP(*target) == DDS_OP_PLC) ++target;
        add_mutable_members(node, target, base, base_offset, path);
        continue;
      }
      const uint32_t member_id = q[1];
      const DDS_XTypes_CompleteStructMember* found = nullptr;
      for (uint32_t i = 0; i < st.member_seq._length; ++i) {
        if (st.member_seq._buffer[i].common.member_id == member_id) found = &st.member_seq._buffer[i];
      }
      if (found == nullptr) {
        throw Error(path + ": member id " + std::to_string(member_id) + " is not in the type information");
      }
      add_member(node, target, found->detail.name, found->common.member_type_id, base_offset, path);
    }
  }

  void add_member(Node& node, const uint32_t* op, const char* name, const TypeId& tid, std::size_t base_offset,
                  const std::string& path) {
    Node::Member m;
    m.name = name;
    m.offset = base_offset + op[1];
    m.external = (*op & DDS_OP_FLAG_EXT) != 0;
    m.type = build_value(op, tid, path + "." + m.name);
    node.members.push_back(std::move(m));
  }

  /// The value described by one ADR instruction (its offset word is the caller's business).
  NodePtr build_value(const uint32_t* op, const TypeId& tid, const std::string& path) {
    const auto type = DDS_OP_TYPE(*op);
    switch (type) {
      case DDS_OP_VAL_1BY:
      case DDS_OP_VAL_2BY:
      case DDS_OP_VAL_4BY:
      case DDS_OP_VAL_8BY:
        return primitive(type, DDS_OP_FLAGS(*op));
      case DDS_OP_VAL_BLN:
        return make_node(Kind::kBool, sizeof(bool));
      case DDS_OP_VAL_STR:
        return make_node(Kind::kString, sizeof(char*));
      case DDS_OP_VAL_BST:
        return make_node(Kind::kBoundedString, op[2]);
      case DDS_OP_VAL_ENU:
        return enumeration(tid, DDS_OP_TYPE_SZ(*op), path);
      case DDS_OP_VAL_BMK:
        return bitmask(tid, DDS_OP_TYPE_SZ(*op), path);
      case DDS_OP_VAL_SEQ:
      case DDS_OP_VAL_BSQ: {
        const uint32_t* args = op + (type == DDS_OP_VAL_BSQ ? 3 : 2);  // after [offset] ([sbound])
        NodePtr n = make_node(Kind::kSequence, sizeof(dds_sequence_t));
        n->element = element(op, false, args, element_of(tid, path), path + "[]");
        n->is_inline = n->element->is_inline;
        return n;
      }
      case DDS_OP_VAL_ARR: {
        NodePtr n = make_node(Kind::kArray, 0);
        n->length = op[2];
        n->dims = array_dims(tid, n->length, path);
        n->element = element(op, true, op + 3, element_of(tid, path), path + "[]");
        n->size = n->length * n->element->size;
        n->is_inline = n->element->is_inline;
        return n;
      }
      case DDS_OP_VAL_EXT: {
        NodePtr n = build_struct(op + DDS_OP_JUMP(op[2]), tid, path);
        if ((*op & DDS_OP_FLAG_EXT) != 0 || (DDS_OP_FLAGS(*op) & DDS_OP_FLAG_OPT) != 0) n->size = op[3];
        return n;
      }
      case DDS_OP_VAL_UNI:
        throw Error(path + ": unions are not supported");
      default:
        throw Error(path + ": unsupported member instruction " + hex(*op));
    }
  }

  /// Element of a sequence (args = words after [offset]/[sbound]) or array (args = after [alen]).
  NodePtr element(const uint32_t* op, bool is_array, const uint32_t* args, const TypeId& etid,
                  const std::string& path) {
    const auto sub = DDS_OP_SUBTYPE(*op);
    switch (sub) {
      case DDS_OP_VAL_1BY:
      case DDS_OP_VAL_2BY:
      case DDS_OP_VAL_4BY:
      case DDS_OP_VAL_8BY:
        return primitive(sub, DDS_OP_FLAGS(*op));
      case DDS_OP_VAL_BLN:
        return make_node(Kind::kBool, sizeof(bool));
      case DDS_OP_VAL_STR:
        return make_node(Kind::kString, sizeof(char*));
      case DDS_OP_VAL_BST:
        return make_node(Kind::kBoundedString, is_array ? args[1] : args[0]);
      case DDS_OP_VAL_ENU:
        return enumeration(etid, DDS_OP_TYPE_SZ(*op), path);
      case DDS_OP_VAL_BMK:
        return bitmask(etid, DDS_OP_TYPE_SZ(*op), path);
      case DDS_OP_VAL_SEQ:
      case DDS_OP_VAL_BSQ:
      case DDS_OP_VAL_ARR:
      case DDS_OP_VAL_STU: {
        const uint32_t jump = is_array ? args[0] : args[1];
        const uint32_t elem_size = is_array ? args[1] : args[0];
        const uint32_t* eops = op + DDS_OP_JUMP(jump);
        // A struct element points at the struct's member list; a collection element at one ADR
        // instruction (offset 0) describing the element.
        NodePtr n = sub == DDS_OP_VAL_STU ? build_struct(eops, etid, path) : build_value(eops, etid, path);
        n->size = elem_size;
        return n;
      }
      case DDS_OP_VAL_UNI:
        throw Error(path + ": unions are not supported");
      default:
        throw Error(path + ": unsupported element instruction " + hex(*op));
    }
  }

  static NodePtr primitive(uint32_t type, uint32_t flags) {
    const bool sgn = (flags & DDS_OP_FLAG_SGN) != 0;
    const bool fp = (flags & DDS_OP_FLAG_FP) != 0;
    switch (type) {
      case DDS_OP_VAL_1BY:
        // Cyclone 0.10 describes both char and int8 as TK_CHAR8 with a signed op: print numbers,
        // as ros2 does for its char/byte fields.
        return make_node(sgn ? Kind::kInt8 : Kind::kUInt8, 1);
      case DDS_OP_VAL_2BY:
        return make_node(sgn ? Kind::kInt16 : Kind::kUInt16, 2);
      case DDS_OP_VAL_4BY:
        return make_node(fp ? Kind::kFloat32 : sgn ? Kind::kInt32 : Kind::kUInt32, 4);
      default:
        return make_node(fp ? Kind::kFloat64 : sgn ? Kind::kInt64 : Kind::kUInt64, 8);
    }
  }

  NodePtr enumeration(const TypeId& tid, uint32_t size, const std::string& path) const {
    const TypeObj& o = require(tid, DDS_XTypes_TK_ENUM, "enum", path);
    NodePtr n = make_node(Kind::kEnum, size);
    n->type_name = o._u.enumerated_type.header.detail.type_name;
    const auto& lits = o._u.enumerated_type.literal_seq;
    for (uint32_t i = 0; i < lits._length; ++i) {
      n->literals.emplace_back(lits._buffer[i].common.value, lits._buffer[i].detail.name);
    }
    return n;
  }

  NodePtr bitmask(const TypeId& tid, uint32_t size, const std::string& path) const {
    const TypeObj& o = require(tid, DDS_XTypes_TK_BITMASK, "bitmask", path);
    NodePtr n = make_node(Kind::kBitmask, size);
    n->type_name = o._u.bitmask_type.header.detail.type_name;
    const auto& flags = o._u.bitmask_type.flag_seq;
    for (uint32_t i = 0; i < flags._length; ++i) {
      n->literals.emplace_back(flags._buffer[i].common.position, flags._buffer[i].detail.name);
    }
    return n;
  }

  /// Words from this ADR instruction to the next member's (next-insn where the op has one).
  static uint32_t next_insn(const uint32_t* op, const std::string& path) {
    const auto sub = DDS_OP_SUBTYPE(*op);
    const bool aggregate_sub = sub == DDS_OP_VAL_SEQ || sub == DDS_OP_VAL_ARR || sub == DDS_OP_VAL_UNI ||
                               sub == DDS_OP_VAL_STU || sub == DDS_OP_VAL_BSQ;
    uint32_t jmp = 0;
    uint32_t fixed = 0;
    switch (DDS_OP_TYPE(*op)) {
      case DDS_OP_VAL_1BY:
      case DDS_OP_VAL_2BY:
      case DDS_OP_VAL_4BY:
      case DDS_OP_VAL_8BY:
      case DDS_OP_VAL_BLN:
      case DDS_OP_VAL_STR:
        return 2;
      case DDS_OP_VAL_BST:
      case DDS_OP_VAL_ENU:
        return 3;
      case DDS_OP_VAL_BMK:
        return 4;
      case DDS_OP_VAL_SEQ:
      case DDS_OP_VAL_BSQ: {
        const uint32_t b = DDS_OP_TYPE(*op) == DDS_OP_VAL_BSQ ? 1 : 0;
        if (aggregate_sub) {
          jmp = DDS_OP_ADR_JMP(op[3 + b]);
          fixed = 4 + b;
        } else {
          return (sub == DDS_OP_VAL_ENU || sub == DDS_OP_VAL_BST ? 3 : sub == DDS_OP_VAL_BMK ? 4 : 2) + b;
        }
        break;
      }
      case DDS_OP_VAL_ARR:
        if (aggregate_sub) {
          jmp = DDS_OP_ADR_JMP(op[3]);
          fixed = 5;
        } else {
          return sub == DDS_OP_VAL_ENU ? 4 : (sub == DDS_OP_VAL_BST || sub == DDS_OP_VAL_BMK) ? 5 : 3;
        }
        break;
      case DDS_OP_VAL_EXT:
        jmp = DDS_OP_ADR_JMP(op[2]);
        fixed = ((*op & DDS_OP_FLAG_EXT) != 0 || (DDS_OP_FLAGS(*op) & DDS_OP_FLAG_OPT) != 0) ? 4 : 3;
        break;
      default:
        throw Error(path + ": unsupported member instruction " + hex(*op));
    }
    return jmp != 0 ? jmp : fixed;
  }

  std::string type_name_;
  ddsi_typemap_t* map_ = nullptr;
  ddsi_typeinfo_t* info_ = nullptr;
  std::map<Hash, const TypeObj*> by_hash_;
  int depth_ = 0;
};

// ---- printing -------------------------------------------------------------------------------

struct Span {
  const uint8_t* data = nullptr;
  std::size_t count = 0;
};

Span elements(const Node& n, const uint8_t* p) {
  if (n.kind == Kind::kArray) return {p, n.length};
  const auto seq = load<dds_sequence_t>(p);
  if (seq._buffer == nullptr) return {};
  return {seq._buffer, seq._length};
}

class Printer {
 public:
  Printer(std::ostream& out, const PrintOptions& options) : out_(out), options_(options) {}

  void members(const Node& s, const uint8_t* base, int indent, bool first_prefixed) {
    for (std::size_t i = 0; i < s.members.size(); ++i) {
      const Node::Member& m = s.members[i];
      if (i != 0 || !first_prefixed) spaces(indent);
      out_ << m.name << ':';
      const uint8_t* p = base + m.offset;
      if (m.external) {
        const void* ptr = load<const void*>(p);
        if (ptr == nullptr) {
          out_ << " null\n";
          continue;
        }
        p = static_cast<const uint8_t*>(ptr);
      }
      after_key(*m.type, p, indent);
    }
  }

  /// A value on its own (`echo --field`): a scalar or inline list on one line, a struct as its
  /// members, a list of structs or lists as a block list.
  void standalone(const Node& n, const uint8_t* p) {
    if (n.is_inline) {
      inline_value(n, p);
      out_ << '\n';
    } else if (n.kind == Kind::kStruct) {
      if (n.members.empty()) {
        out_ << "{}\n";
      } else {
        members(n, p, 0, false);
      }
    } else {
      const Span s = elements(n, p);
      if (s.count == 0) {
        out_ << "[]\n";
      } else {
        block_list(n, s, 0, false);
      }
    }
  }

  /// Comma-separated scalars of `n` at `p` (see SamplePrinter::print_csv).
  void csv(const Node& n, const uint8_t* p, bool& first) {
    switch (n.kind) {
      case Kind::kStruct:
        for (const Node::Member& m : n.members) {
          const uint8_t* mp = p + m.offset;
          if (m.external) {
            mp = static_cast<const uint8_t*>(load<const void*>(mp));
            if (mp == nullptr) {
              separator(first);  // absent: one empty value
              continue;
            }
          }
          csv(*m.type, mp, first);
        }
        return;
      case Kind::kSequence:
      case Kind::kArray: {
        const Span s = elements(n, p);
        for (std::size_t k = 0; k < s.count; ++k) csv(*n.element, s.data + k * n.element->size, first);
        return;
      }
      case Kind::kString: {
        separator(first);
        const char* text = load<const char*>(p);
        if (text != nullptr) csv_string(text, std::strlen(text));
        return;
      }
      case Kind::kBoundedString: {
        separator(first);
        const char* text = reinterpret_cast<const char*>(p);
        std::size_t len = 0;
        while (len < n.size && text[len] != '\0') ++len;
        csv_string(text, len);
        return;
      }
      default:
        separator(first);
        scalar(n, p);
    }
  }

 private:
  void separator(bool& first) {
    if (!first) out_.put(',');
    first = false;
  }

  void csv_string(const char* text, std::size_t len) {
    bool quote = false;
    for (std::size_t i = 0; i < len; ++i) {
      quote = quote || text[i] == ',' || text[i] == '"' || text[i] == '\n' || text[i] == '\r';
    }
    if (!quote) {
      out_.write(text, static_cast<std::streamsize>(len));
      return;
    }
    out_.put('"');
    for (std::size_t i = 0; i < len; ++i) {
      if (text[i] == '"') out_.put('"');
      out_.put(text[i]);
    }
    out_.put('"');
  }

  std::size_t shown(std::size_t count) const {
    return options_.max_elements == 0 ? count : std::min(count, options_.max_elements);
  }

  void spaces(int n) {
    for (int i = 0; i < n; ++i) out_.put(' ');
  }

  void after_key(const Node& n, const uint8_t* p, int indent) {
    if (n.is_inline) {
      out_ << ' ';
      inline_value(n, p);
      out_ << '\n';
    } else if (n.kind == Kind::kStruct) {
      if (n.members.empty()) {
        out_ << " {}\n";
      } else {
        out_ << '\n';
        members(n, p, indent + 2, false);
      }
    } else {
      const Span s = elements(n, p);
      if (s.count == 0) {
        out_ << " []\n";
      } else {
        out_ << '\n';
        block_list(n, s, indent, false);  // YAML "indentless" sequence, as ros2 prints it
      }
    }
  }

  void block_list(const Node& n, const Span& s, int indent, bool first_prefixed) {
    const Node& e = *n.element;
    const std::size_t count = shown(s.count);
    for (std::size_t k = 0; k < count; ++k) {
      if (k != 0 || !first_prefixed) spaces(indent);
      out_ << "- ";
      const uint8_t* ep = s.data + k * e.size;
      if (e.kind == Kind::kStruct) {
        if (e.members.empty()) {
          out_ << "{}\n";
        } else {
          members(e, ep, indent + 2, true);
        }
      } else {
        const Span es = elements(e, ep);
        if (es.count == 0) {
          out_ << "[]\n";
        } else {
          block_list(e, es, indent + 2, true);
        }
      }
    }
    if (count < s.count) {
      spaces(indent);
      out_ << "- ... (" << s.count << " total)\n";
    }
  }

  void inline_value(const Node& n, const uint8_t* p) {
    if (n.kind != Kind::kSequence && n.kind != Kind::kArray) {
      scalar(n, p);
      return;
    }
    const Span s = elements(n, p);
    const std::size_t count = shown(s.count);
    out_ << '[';
    for (std::size_t k = 0; k < count; ++k) {
      if (k != 0) out_ << ", ";
      inline_value(*n.element, s.data + k * n.element->size);
    }
    if (count < s.count) out_ << (count != 0 ? ", " : "") << "... (" << s.count << " total)";
    out_ << ']';
  }

  void scalar(const Node& n, const uint8_t* p) {
    switch (n.kind) {
      case Kind::kBool:
        out_ << (load<bool>(p) ? "true" : "false");
        break;
      case Kind::kInt8:
        out_ << static_cast<int>(load<int8_t>(p));
        break;
      case Kind::kUInt8:
        out_ << static_cast<unsigned>(load<uint8_t>(p));
        break;
      case Kind::kInt16:
        out_ << load<int16_t>(p);
        break;
      case Kind::kUInt16:
        out_ << load<uint16_t>(p);
        break;
      case Kind::kInt32:
        out_ << load<int32_t>(p);
        break;
      case Kind::kUInt32:
        out_ << load<uint32_t>(p);
        break;
      case Kind::kInt64:
        out_ << load<int64_t>(p);
        break;
      case Kind::kUInt64:
        out_ << load<uint64_t>(p);
        break;
      case Kind::kFloat32:
        out_ << format_float(load<float>(p));
        break;
      case Kind::kFloat64:
        out_ << format_double(load<double>(p));
        break;
      case Kind::kString: {
        const char* s = load<const char*>(p);
        if (s == nullptr) {
          out_ << "null";
        } else {
          out_ << quote_string(s, std::strlen(s));
        }
        break;
      }
      case Kind::kBoundedString: {
        const char* s = reinterpret_cast<const char*>(p);
        std::size_t len = 0;
        while (len < n.size && s[len] != '\0') ++len;
        out_ << quote_string(s, len);
        break;
      }
      case Kind::kEnum: {
        const int64_t v = load_signed(p, n.size);
        for (const auto& [value, name] : n.literals) {
          if (value == v) {
            out_ << name;
            return;
          }
        }
        out_ << v;  // a value outside the enum's literals
        break;
      }
      case Kind::kBitmask: {
        uint64_t v = load_unsigned(p, n.size);
        if (v == 0) {
          out_ << '0';
          break;
        }
        bool first = true;
        for (const auto& [position, name] : n.literals) {
          const uint64_t bit = uint64_t{1} << position;
          if ((v & bit) != 0) {
            out_ << (first ? "" : " | ") << name;
            first = false;
            v &= ~bit;
          }
        }
        if (v != 0) out_ << (first ? "" : " | ") << hex(v);
        break;
      }
      default:
        break;
    }
  }

  std::ostream& out_;
  const PrintOptions& options_;
};

/// Python-repr-like text from the shortest scientific form "[-]d[.ddd]e[+-]XX" of std::to_chars.
std::string repr_from_scientific(const char* first, const char* last) {
  std::string sci(first, last);
  std::string sign;
  if (!sci.empty() && sci[0] == '-') {
    sign = "-";
    sci.erase(0, 1);
  }
  const std::size_t e = sci.find('e');
  if (e == std::string::npos) return sign + sci;
  int exponent = 0;
  {
    std::size_t i = e + 1;
    bool negative = false;
    if (i < sci.size() && (sci[i] == '+' || sci[i] == '-')) negative = sci[i++] == '-';
    for (; i < sci.size(); ++i) exponent = exponent * 10 + (sci[i] - '0');
    if (negative) exponent = -exponent;
  }
  if (exponent < -4 || exponent >= 16) return sign + sci;
  std::string digits;
  for (std::size_t i = 0; i < e; ++i) {
    if (sci[i] != '.') digits += sci[i];
  }
  std::string s = sign;
  if (exponent >= 0) {
    const std::size_t int_digits = static_cast<std::size_t>(exponent) + 1;
    if (digits.size() <= int_digits) {
      s += digits + std::string(int_digits - digits.size(), '0') + ".0";
    } else {
      s += digits.substr(0, int_digits) + "." + digits.substr(int_digits);
    }
  } else {
    s += "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
  }
  return s;
}

}  // namespace

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific);
  return repr_from_scientific(buf, r.ptr);
}

std::string format_float(float value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value < 0 ? "-inf" : "inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::scientific);
  return repr_from_scientific(buf, r.ptr);
}

std::string quote_string(const char* text, std::size_t length) {
  bool control = false;
  for (std::size_t i = 0; i < length; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) control = true;
  }
  std::string s;
  s.reserve(length + 2);
  if (!control) {
    s += '\'';
    for (std::size_t i = 0; i < length; ++i) {
      if (text[i] == '\'') s += '\'';
      s += text[i];
    }
    s += '\'';
    return s;
  }
  s += '"';
  for (std::size_t i = 0; i < length; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    switch (c) {
      case '\n':
        s += "\\n";
        break;
      case '\t':
        s += "\\t";
        break;
      case '\r':
        s += "\\r";
        break;
      case '"':
        s += "\\\"";
        break;
      case '\\':
        s += "\\\\";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          static const char* kHex = "0123456789abcdef";
          s += "\\x";
          s += kHex[c >> 4];
          s += kHex[c & 0xf];
        } else {
          s += static_cast<char>(c);
        }
    }
  }
  s += '"';
  return s;
}

SamplePrinter::SamplePrinter(const dds_topic_descriptor_t& desc)
    : type_name_(desc.m_typename != nullptr ? desc.m_typename : "") {
  Builder builder(desc);
  root_ = builder.build_root(desc.m_ops, desc.m_size);
}

SamplePrinter::~SamplePrinter() = default;
SamplePrinter::SamplePrinter(SamplePrinter&&) noexcept = default;
SamplePrinter& SamplePrinter::operator=(SamplePrinter&&) noexcept = default;

void SamplePrinter::print(const void* sample, std::ostream& out, const PrintOptions& options) const {
  if (root_->members.empty()) {
    out << "{}\n";
    return;
  }
  Printer printer(out, options);
  printer.members(*root_, static_cast<const uint8_t*>(sample), 0, false);
}

FieldPath SamplePrinter::field(const std::string& path) const {
  FieldPath f;
  f.text = path;
  const Node* n = root_.get();
  std::size_t pos = 0;
  std::string done;  // the part of the path resolved so far, for messages
  auto fail = [&](const std::string& why) -> void { throw Error("field '" + path + "': " + why); };
  if (path.empty()) fail("the path is empty");
  while (pos < path.size()) {
    if (path[pos] == '[') {
      const std::size_t close = path.find(']', pos);
      if (close == std::string::npos) fail("'[' without ']'");
      const std::string digits = path.substr(pos + 1, close - pos - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
        fail("'[" + digits + "]' is not an index");
      }
      if (n->kind != Kind::kSequence && n->kind != Kind::kArray) {
        fail("'" + (done.empty() ? std::string("(message)") : done) + "' is no sequence or array");
      }
      FieldPath::Step step;
      step.is_index = true;
      step.index = std::stoul(digits);
      if (n->kind == Kind::kArray && step.index >= n->length) {
        fail("index " + digits + " is beyond '" + done + "' (" + std::to_string(n->length) + " elements)");
      }
      f.steps.push_back(step);
      done += "[" + digits + "]";
      n = n->element.get();
      pos = close + 1;
      if (pos < path.size() && path[pos] == '.') ++pos;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", pos);
    const std::string name = path.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (name.empty()) fail("an empty member name");
    if (n->kind != Kind::kStruct) fail("'" + done + "' has no members");
    FieldPath::Step step;
    bool found = false;
    for (std::size_t i = 0; i < n->members.size() && !found; ++i) {
      if (n->members[i].name == name) {
        step.member = i;
        found = true;
      }
    }
    if (!found) {
      std::string names;
      for (const Node::Member& m : n->members) names += (names.empty() ? "" : ", ") + m.name;
      fail("'" + name + "' is no member of " + (done.empty() ? type_name_ : "'" + done + "'") + " (members: " + names +
           ")");
    }
    f.steps.push_back(step);
    done += (done.empty() ? "" : ".") + name;
    n = n->members[step.member].type.get();
    pos = end == std::string::npos ? path.size() : end;
    if (pos < path.size() && path[pos] == '.') {
      ++pos;
      if (pos == path.size()) fail("an empty member name");
    }
  }
  f.node = n;
  return f;
}

const uint8_t* locate(const SamplePrinter::Node& root, const FieldPath& field, const uint8_t* base) {
  const SamplePrinter::Node* n = &root;
  const uint8_t* p = base;
  for (const FieldPath::Step& step : field.steps) {
    if (step.is_index) {
      const Span s = elements(*n, p);
      if (step.index >= s.count) return nullptr;
      n = n->element.get();
      p = s.data + step.index * n->size;
    } else {
      const SamplePrinter::Node::Member& m = n->members[step.member];
      p += m.offset;
      if (m.external) {
        p = static_cast<const uint8_t*>(load<const void*>(p));
        if (p == nullptr) return nullptr;
      }
      n = m.type.get();
    }
  }
  return p;
}

bool SamplePrinter::print_field(const void* sample, const FieldPath& field, std::ostream& out,
                                const PrintOptions& options) const {
  const uint8_t* p = locate(*root_, field, static_cast<const uint8_t*>(sample));
  if (p == nullptr) return false;
  Printer(out, options).standalone(*field.node, p);
  return true;
}

bool SamplePrinter::print_csv(const void* sample, std::ostream& out, const FieldPath* field) const {
  const Node* n = root_.get();
  const uint8_t* p = static_cast<const uint8_t*>(sample);
  if (field != nullptr) {
    p = locate(*root_, *field, p);
    if (p == nullptr) return false;
    n = field->node;
  }
  const PrintOptions all;
  bool first = true;
  Printer(out, all).csv(*n, p, first);
  return true;
}

namespace {

/// IDL text of a type tree: every struct and enum once, dependencies first.
class IdlWriter {
 public:
  std::string text;

  void define(const Node& n) {
    if (n.kind == Kind::kSequence || n.kind == Kind::kArray) {
      define(*n.element);
      return;
    }
    if (n.kind != Kind::kStruct && n.kind != Kind::kEnum && n.kind != Kind::kBitmask) return;
    if (n.type_name.empty() || !defined_.insert(n.type_name).second) return;
    if (n.kind == Kind::kEnum || n.kind == Kind::kBitmask) {
      text += std::string(n.kind == Kind::kEnum ? "enum " : "bitmask ") + n.type_name + " {\n";
      for (std::size_t i = 0; i < n.literals.size(); ++i) {
        text += "  " + n.literals[i].second;
        if (n.kind == Kind::kEnum) text += " = " + std::to_string(n.literals[i].first);
        if (n.kind == Kind::kBitmask) text += " = 1 << " + std::to_string(n.literals[i].first);
        text += i + 1 < n.literals.size() ? ",\n" : "\n";
      }
      text += "};\n\n";
      return;
    }
    for (const Node::Member& m : n.members) define(*m.type);
    text += "@" + n.extensibility + "\nstruct " + n.type_name + " {\n";
    for (const Node::Member& m : n.members) {
      text += "  ";
      if (m.external) text += "@optional ";
      std::string dims;
      const Node* t = m.type.get();
      while (t->kind == Kind::kArray) {
        for (std::size_t d : t->dims) dims += "[" + std::to_string(d) + "]";
        t = t->element.get();
      }
      text += type_text(*t) + " " + m.name + dims + ";\n";
    }
    text += "};\n\n";
  }

 private:
  static std::string type_text(const Node& n) {
    switch (n.kind) {
      case Kind::kBoundedString:
        return "string<" + std::to_string(n.size - 1) + ">";
      case Kind::kSequence:
        return "sequence<" + type_text(*n.element) + ">";
      case Kind::kArray: {
        // An array inside a sequence: IDL needs a typedef; show its shape instead.
        std::string dims;
        for (std::size_t d : n.dims) dims += "[" + std::to_string(d) + "]";
        return type_text(*n.element) + dims;
      }
      case Kind::kStruct:
      case Kind::kEnum:
      case Kind::kBitmask:
        return n.type_name;
      default:
        return idl_name(n.kind);
    }
  }

  std::set<std::string> defined_;
};

}  // namespace

std::string SamplePrinter::idl() const {
  IdlWriter w;
  w.define(*root_);
  if (!w.text.empty()) w.text.pop_back();  // one newline at the end
  return w.text;
}

std::string SamplePrinter::to_string(const void* sample, const PrintOptions& options) const {
  std::ostringstream os;
  print(sample, os, options);
  return os.str();
}

}  // namespace tabv::introspect
