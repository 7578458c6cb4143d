/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: the sub-model families of pair tlsph (EOS, strength: one model chosen;
   failure: a set of kinds), in the shape of LAMMPS GRANULAR's sub-models. Each model is
   a small struct with

     static constexpr const char *name;            // its keyword word: "eos <name> ..."
     template <class V> void each_coefficient(V &&v);    // v("coefficient name", member)
     void read(CoeffWords &w);                     // its coefficients and their checks

   plus the physics its family calls (tlsph_eos.h, tlsph_strength.h, tlsph_failure.h). The
   family is the list of models, Choice<ModelA, ModelB, ...> or Set<...>: that list is the
   registry. The reader finds
   a model by its name; the pair calls the chosen one through visit(), a switch on a small
   integer that the compiler resolves statically (no virtual call per particle).
   Every model's coefficients are kept (a few doubles per type), so a restart file lists
   them all by name and a model added later reads older files with its defaults.
------------------------------------------------------------------------- */
#ifndef TLSPH_SUBMODEL_H
#define TLSPH_SUBMODEL_H

#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace TLSPH {

// "a, b or c", for the message of an unknown name
inline std::string or_list(const std::vector<std::string> &names)
{
  std::string s;
  for (size_t i = 0; i < names.size(); i++)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

// the models of a family, held by value (a few doubles each)
template <class... Models> struct Family {
  static constexpr int count = sizeof...(Models);
  std::tuple<Models...> models;

  template <class M> static constexpr int index_of()
  {
    int i = 0, found = -1;
    ((std::is_same_v<M, Models> ? (found = i, ++i) : ++i), ...);
    return found;
  }
  template <class M> M &get() { return std::get<M>(models); }
  template <class M> const M &get() const { return std::get<M>(models); }

  // the models' names, "a, b or c", for the message of an unknown one
  static std::string names() { return or_list({Models::name...}); }

  template <class V> void each_coefficient(V &&v)
  {
    std::apply([&](auto &...m) { (m.each_coefficient(v), ...); }, models);
  }

  // on_found(index, model) for the model named name; false if there is none
  template <class F> bool find(const std::string &name, F &&on_found)
  {
    return find_from<0>(name, on_found);
  }

 private:
  template <int I, class F> bool find_from(const std::string &name, F &on_found)
  {
    if constexpr (I < count) {
      if (name != std::tuple_element_t<I, std::tuple<Models...>>::name)
        return find_from<I + 1>(name, on_found);
      on_found(I, std::get<I>(models));
      return true;
    } else
      return false;
  }
};

// exactly one model of the family acts (EOS, strength); the first is the default
template <class... Models> struct Choice : Family<Models...> {
  using Base = Family<Models...>;
  using Base::count;
  int kind = 0;    // index of the chosen model in Models...

  template <class M> bool is() const { return kind == Base::template index_of<M>(); }

  // f(chosen model): the one dispatch point of the family
  template <class F> decltype(auto) visit(F &&f) const
  {
    return visit_from<0>(std::forward<F>(f));
  }

  // the model named name becomes the chosen one; on_chosen(model) reads it
  template <class F> bool choose(const std::string &name, F &&on_chosen)
  {
    return this->find(name, [&](int index, auto &model) {
      kind = index;
      on_chosen(model);
    });
  }

 private:
  template <int I, class F> decltype(auto) visit_from(F &&f) const
  {
    if constexpr (I + 1 == count)
      return f(std::get<I>(this->models));
    else if (kind == I)
      return f(std::get<I>(this->models));
    else
      return visit_from<I + 1>(std::forward<F>(f));
  }
};

// any number of the family's models act together (failure kinds); each knows by its
// coefficients whether it is on()
template <class... Models> struct Set : Family<Models...> {
  template <class F> bool choose(const std::string &name, F &&on_chosen)
  {
    return this->find(name, [&](int, auto &model) { on_chosen(model); });
  }
  bool any() const
  {
    return std::apply([](const auto &...m) { return (m.on() || ...); }, this->models);
  }
  template <class F> void each_on(F &&f) const
  {
    std::apply([&](const auto &...m) { ((m.on() ? f(m) : void()), ...); }, this->models);
  }
};

}    // namespace TLSPH
#endif
