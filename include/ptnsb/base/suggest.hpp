#pragma once
/// "Did you mean": the closest of a set of known names to a misspelt one, for the errors that name
/// an unknown key (`--set gama=6`, Scene.from_dict, a scene file) or an unknown scene name.
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

namespace ptnsb {

/// The optimal string alignment distance (Damerau-Levenshtein without repeated edits): the fewest
/// insertions, deletions, substitutions and swaps of two adjacent characters that turn `a` into
/// `b`. Case-sensitive, byte by byte.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` by edit_distance, if it is close enough to be a slip: at most
/// 1 edit for words of up to 4 characters, 2 up to 8, 3 beyond (and fewer than the word's length,
/// so that a 1-character word matches nothing but a 1-edit neighbour). The first of equally close
/// candidates wins; "" when none is close enough or `word` is itself a candidate.
std::string closest_name(std::string_view word, std::span<const std::string_view> candidates);

/// "did you mean 'NAME'? " for closest_name(word, candidates), or "" when there is none: the
/// prefix of an error's "expected ..." part.
std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates);

}  // namespace ptnsb
