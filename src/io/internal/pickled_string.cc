#include "io/internal/pickled_string.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "io/npy_header.h"

namespace mdvae {
namespace {

// An inert Python value. Containers are shared (memo and stack hold the same
// list, as Python references do) so that APPEND after BINPUT is seen by both. Values are
// owned by the machine that made them and referenced by plain pointers: a pickle can make
// a list that contains itself, which reference counting would never free.
struct PyValue {
  enum Kind { kNone, kBool, kInt, kFloat, kStr, kBytes, kTuple, kList, kDict, kGlobal, kCall, kMark };
  Kind kind = kNone;
  std::string text;  // kStr (UTF-8), kBytes, kGlobal ("module.name")
  int64_t number = 0;
  std::vector<PyValue*> items;  // kTuple/kList; kCall: {callable, args}
  PyValue* state = nullptr;      // set by BUILD
};
using Value = PyValue*;

const char* KindName(PyValue::Kind k) {
  switch (k) {
    case PyValue::kNone: return "None";
    case PyValue::kBool: return "bool";
    case PyValue::kInt: return "int";
    case PyValue::kFloat: return "float";
    case PyValue::kStr: return "str";
    case PyValue::kBytes: return "bytes";
    case PyValue::kTuple: return "tuple";
    case PyValue::kList: return "list";
    case PyValue::kDict: return "dict";
    case PyValue::kGlobal: return "global";
    case PyValue::kCall: return "object";
    case PyValue::kMark: return "mark";
  }
  return "?";
}

class PickleMachine {
 public:
  PickleMachine(const std::string& bytes, const std::string& where) : s_(bytes), where_(where) {}

  Value Run() {
    while (true) {
      const uint8_t op = Byte();
      switch (op) {
        case 0x80: Take(1); break;  // PROTO
        case 0x95: Take(8); break;  // FRAME
        case 'c': {                 // GLOBAL "module\nname\n"
          auto g = Make(PyValue::kGlobal);
          const std::string module = Line();  // two statements: operand order is unspecified
          g->text = module + "." + Line();
          Push(g);
          break;
        }
        case 0x93: {  // STACK_GLOBAL
          Value name = Pop(), module = Pop();
          if (name->kind != PyValue::kStr || module->kind != PyValue::kStr) Corrupt("bad STACK_GLOBAL");
          auto g = Make(PyValue::kGlobal);
          g->text = module->text + "." + name->text;
          Push(g);
          break;
        }
        case 0x8c: PushText(PyValue::kStr, Unsigned(1)); break;  // SHORT_BINUNICODE
        case 'X': PushText(PyValue::kStr, Unsigned(4)); break;   // BINUNICODE
        case 0x8d: PushText(PyValue::kStr, Unsigned(8)); break;  // BINUNICODE8
        case 'U': PushText(PyValue::kBytes, Unsigned(1)); break;  // SHORT_BINSTRING
        case 'T': PushText(PyValue::kBytes, Unsigned(4)); break;  // BINSTRING
        case 'C': PushText(PyValue::kBytes, Unsigned(1)); break;  // SHORT_BINBYTES
        case 'B': PushText(PyValue::kBytes, Unsigned(4)); break;  // BINBYTES
        case 0x8e: PushText(PyValue::kBytes, Unsigned(8)); break;  // BINBYTES8
        case 'K': PushInt(static_cast<int64_t>(Unsigned(1))); break;  // BININT1
        case 'M': PushInt(static_cast<int64_t>(Unsigned(2))); break;  // BININT2
        case 'J': PushInt(static_cast<int32_t>(Unsigned(4))); break;  // BININT
        case 0x8a: {                                                 // LONG1
          const uint64_t n = Unsigned(1);
          if (n > 8) Unsupported("integer wider than 64 bits");
          uint64_t v = n ? Unsigned(static_cast<int>(n)) : 0;
          if (n > 0 && n < 8 && (v >> (8 * n - 1)) & 1) v |= ~uint64_t{0} << (8 * n);  // sign-extend
          PushInt(static_cast<int64_t>(v));
          break;
        }
        case 'G': Take(8); Push(Make(PyValue::kFloat)); break;  // BINFLOAT (value unused)
        case 'N': Push(Make(PyValue::kNone)); break;
        case 0x88: case 0x89: {  // NEWTRUE / NEWFALSE
          auto b = Make(PyValue::kBool);
          b->number = op == 0x88;
          Push(b);
          break;
        }
        case '(': Push(Make(PyValue::kMark)); break;
        case ')': Push(Make(PyValue::kTuple)); break;
        case 0x85: case 0x86: case 0x87: {  // TUPLE1..3
          auto t = Make(PyValue::kTuple);
          t->items.resize(op - 0x84);
          for (size_t i = t->items.size(); i-- > 0;) t->items[i] = Pop();
          Push(t);
          break;
        }
        case 't': case 'l': {  // TUPLE / LIST from the mark
          auto t = Make(op == 't' ? PyValue::kTuple : PyValue::kList);
          t->items = PopToMark();
          Push(t);
          break;
        }
        case ']': Push(Make(PyValue::kList)); break;
        case 'a': {  // APPEND
          Value v = Pop();
          ListOnTop()->items.push_back(v);
          break;
        }
        case 'e': {  // APPENDS
          auto items = PopToMark();
          auto& list = ListOnTop()->items;
          list.insert(list.end(), items.begin(), items.end());
          break;
        }
        case '}': Push(Make(PyValue::kDict)); break;
        case 'd': PopToMark(); Push(Make(PyValue::kDict)); break;  // contents unused
        case 's': Pop(); Pop(); DictOnTop(); break;                 // SETITEM
        case 'u': PopToMark(); DictOnTop(); break;                  // SETITEMS
        case 'q': Memo(Unsigned(1)); break;                         // BINPUT
        case 'r': Memo(Unsigned(4)); break;                         // LONG_BINPUT
        case 0x94: Memo(memo_.size()); break;                       // MEMOIZE
        case 'h': Push(Recall(Unsigned(1))); break;                 // BINGET
        case 'j': Push(Recall(Unsigned(4))); break;                 // LONG_BINGET
        case 'R': case 0x81: {  // REDUCE / NEWOBJ: record, never call
          Value args = Pop(), callable = Pop();
          auto call = Make(PyValue::kCall);
          call->items = {callable, args};
          Push(call);
          break;
        }
        case 'b': {  // BUILD
          Value state = Pop();
          Top()->state = state;
          break;
        }
        case '0': Pop(); break;  // POP
        case '.': {              // STOP
          if (stack_.size() != 1) Corrupt("stack not empty at STOP");
          return stack_.back();
        }
        default: {
          char hex[8];
          std::snprintf(hex, sizeof hex, "0x%02x", op);
          Unsupported(std::string("pickle opcode ") + hex + " is not supported");
        }
      }
    }
  }

 private:
  Value Make(PyValue::Kind kind) {
    arena_.push_back(std::make_unique<PyValue>());
    arena_.back()->kind = kind;
    return arena_.back().get();
  }
  [[noreturn]] void Corrupt(const std::string& what) const {
    throw Error(where_, "corrupt pickle in object array (" + what + ")");
  }
  [[noreturn]] void Unsupported(const std::string& what) const {
    throw UnsupportedNpyError(where_, "unsupported object array: " + what);
  }
  uint8_t Byte() {
    if (pos_ >= s_.size()) Corrupt("ends before STOP");
    return static_cast<uint8_t>(s_[pos_++]);
  }
  std::string Take(uint64_t n) {
    if (n > s_.size() - pos_) Corrupt("truncated");
    std::string out = s_.substr(pos_, n);
    pos_ += n;
    return out;
  }
  uint64_t Unsigned(int n) {
    const std::string b = Take(n);
    uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(b[i]);
    return v;
  }
  std::string Line() {
    const size_t end = s_.find('\n', pos_);
    if (end == std::string::npos) Corrupt("unterminated GLOBAL");
    std::string out = s_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return out;
  }
  void Push(Value v) {
    if (stack_.size() > 10000) Unsupported("pickle too deep");
    stack_.push_back(std::move(v));
  }
  void PushText(PyValue::Kind kind, uint64_t n) {
    auto v = Make(kind);
    v->text = Take(n);
    Push(v);
  }
  void PushInt(int64_t n) {
    auto v = Make(PyValue::kInt);
    v->number = n;
    Push(v);
  }
  Value Top() {
    if (stack_.empty() || stack_.back()->kind == PyValue::kMark) Corrupt("stack underflow");
    return stack_.back();
  }
  Value Pop() {
    Value v = Top();
    stack_.pop_back();
    return v;
  }
  std::vector<Value> PopToMark() {
    size_t m = stack_.size();
    while (m > 0 && stack_[m - 1]->kind != PyValue::kMark) --m;
    if (m == 0) Corrupt("no MARK");
    std::vector<Value> items(stack_.begin() + m, stack_.end());
    stack_.resize(m - 1);
    return items;
  }
  Value ListOnTop() {
    Value v = Top();
    if (v->kind != PyValue::kList) Unsupported("append to a " + std::string(KindName(v->kind)));
    return v;
  }
  void DictOnTop() {
    if (Top()->kind != PyValue::kDict) Corrupt("SETITEM without a dict");
  }
  void Memo(uint64_t index) { memo_[index] = Top(); }
  Value Recall(uint64_t index) {
    auto it = memo_.find(index);
    if (it == memo_.end()) Corrupt("memo key missing");
    return it->second;
  }

  const std::string& s_;
  const std::string& where_;
  size_t pos_ = 0;
  std::vector<std::unique_ptr<PyValue>> arena_;  // every value made, freed with the machine
  std::vector<Value> stack_;
  std::map<uint64_t, Value> memo_;
};

bool IsReconstruct(const Value& v) {
  return v->kind == PyValue::kGlobal &&
         (v->text == "numpy.core.multiarray._reconstruct" || v->text == "numpy._core.multiarray._reconstruct");
}

}  // namespace

std::string ExtractPickledString(const std::string& pickle, const std::string& where) {
  PickleMachine machine(pickle, where);  // owns the values root points into
  const Value root = machine.Run();
  if (root->kind == PyValue::kStr || root->kind == PyValue::kBytes) return root->text;
  // ndarray pickles as _reconstruct(ndarray, (0,), b'b') then BUILD with the
  // state (version, shape, dtype, is_fortran, [elements...]).
  if (root->kind != PyValue::kCall || !IsReconstruct(root->items[0]) || !root->state ||
      root->state->kind != PyValue::kTuple || root->state->items.size() != 5 ||
      root->state->items[4]->kind != PyValue::kList) {
    throw UnsupportedNpyError(where, "unsupported object array: the pickle is not a numpy array of str");
  }
  const auto& elements = root->state->items[4]->items;
  if (elements.size() != 1) {
    throw UnsupportedNpyError(where, "unsupported object array: holds " + std::to_string(elements.size()) +
                                         " elements, expected one str");
  }
  const Value& e = elements[0];
  if (e->kind == PyValue::kStr || e->kind == PyValue::kBytes) return e->text;
  // Protocol 2 spells bytes as _codecs.encode(str, 'latin1').
  if (e->kind == PyValue::kCall && e->items[0]->kind == PyValue::kGlobal && e->items[0]->text == "_codecs.encode" &&
      e->items[1]->kind == PyValue::kTuple && !e->items[1]->items.empty() &&
      e->items[1]->items[0]->kind == PyValue::kStr) {
    return e->items[1]->items[0]->text;
  }
  throw UnsupportedNpyError(where, std::string("unsupported object array: holds a Python ") + KindName(e->kind) +
                                       ", expected a str");
}

}  // namespace mdvae
