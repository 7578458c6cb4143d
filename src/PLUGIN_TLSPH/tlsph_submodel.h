/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: one choice among the models of a sub-model family (EOS, strength), in the
   shape of LAMMPS GRANULAR's sub-models. Each model is a small struct with

     static constexpr const char *name;            // its keyword word: "eos <name> ..."
     template <class V> void each_coefficient(V &&v);    // v("coefficient name", member)
     void read(CoeffWords &w);                     // its coefficients and their checks

   plus the physics its family calls (tlsph_eos.h, tlsph_strength.h). The family is the
   list of models, Choice<ModelA, ModelB, ...>: that list is the registry. The reader finds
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

namespace TLSPH {

template <class... Models> struct Choice {
  static constexpr int count = sizeof...(Models);
  int kind = 0;    // index of the chosen model in Models...
  std::tuple<Models...> models;

  template <class M> static constexpr int index_of()
  {
    int i = 0, found = -1;
    ((std::is_same_v<M, Models> ? (found = i, ++i) : ++i), ...);
    return found;
  }
  template <class M> bool is() const { return kind == index_of<M>(); }
  template <class M> M &get() { return std::get<M>(models); }
  template <class M> const M &get() const { return std::get<M>(models); }

  // f(chosen model): the one dispatch point of the family
  template <class F> decltype(auto) visit(F &&f) const
  {
    return visit_from<0>(std::forward<F>(f));
  }

  // the model named name: choose it and return true, else false
  template <class F> bool choose(const std::string &name, F &&on_chosen)
  {
    bool found = false;
    choose_from<0>(name, on_chosen, found);
    return found;
  }

  // the models' names, "a, b or c", for the message of an unknown one
  static std::string names()
  {
    std::string s;
    int i = 0;
    ((s += (i == 0 ? "" : i + 1 == count ? " or " : ", ") + std::string(Models::name), ++i), ...);
    return s;
  }

  template <class V> void each_coefficient(V &&v)
  {
    std::apply([&](auto &...m) { (m.each_coefficient(v), ...); }, models);
  }

 private:
  template <int I, class F> decltype(auto) visit_from(F &&f) const
  {
    if constexpr (I + 1 == count)
      return f(std::get<I>(models));
    else if (kind == I)
      return f(std::get<I>(models));
    else
      return visit_from<I + 1>(std::forward<F>(f));
  }
  template <int I, class F> void choose_from(const std::string &name, F &on_chosen, bool &found)
  {
    if constexpr (I < count) {
      if (name == std::tuple_element_t<I, std::tuple<Models...>>::name) {
        kind = I;
        found = true;
        on_chosen(std::get<I>(models));
      } else
        choose_from<I + 1>(name, on_chosen, found);
    }
  }
};

}    // namespace TLSPH
#endif
