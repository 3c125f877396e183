#pragma once
namespace tdgr {

// What the previous-frame half of an episode's first observation holds (cw10-tasks.md §1.3, quirk b).
// fresh: the current frame (prev = current; the project's default). metaworld: Meta-World's behaviour,
// the last frame this task object observed in its previous episode (a brand-new task object: the frame
// of its scene's defaults at construction), so an episode depends on the one before it on the same
// object; forget_previous_episode() makes the next episode start as on a brand-new object.
enum class ResetObs { fresh, metaworld };
const char* reset_obs_name(ResetObs mode);
// "fresh" or "metaworld"; false for anything else.
bool parse_reset_obs(const char* name, ResetObs* out);

}  // namespace tdgr
