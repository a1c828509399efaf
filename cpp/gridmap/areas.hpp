#pragma once
/** \file areas.hpp
 *  \brief Area (room) segmentation of free space by a watershed on the distance transform (thesis §3.3.2).
 *
 *  Free space is flooded from markers along widest paths of the distance transform (a watershed of
 *  -distance: every pixel joins the marker it reaches through the widest bottleneck), so borders fall on
 *  the narrowest passages: doors. Doors given by the user are barriers.
 *  - With room tags, each tag is a marker (moved uphill to the nearest maximum of the distance).
 *  - Automatic mode finds its own markers: maxima of the distance transform that are separated from a
 *    higher maximum by a saddle at most door_ratio times their height (a door between two rooms) are
 *    rooms of their own; the others are bumps of one room (union-find over pixels in decreasing distance,
 *    i.e. the persistence of the maxima).
 *  Obstacle specks and furniture (blobs joined neither to the walls nor to the map's border, at most
 *  furniture_size wide) do not shape the distance transform: they split no room, and stay out of every area.
 *  Segments smaller than min_area, or too narrow to hold a disk of diameter min_width, join the
 *  neighbour they share the longest border with; isolated ones are left out (label 0).
 */
#include <cstdint>
#include <vector>

#include "gridmap/types.hpp"
#include "gridmap/walls.hpp"

namespace knowbot {
namespace gridmap {

/** \brief Parameters of the segmentation (lengths in pixels). */
struct AreaParams {
  double door_ratio = 0.8;       ///< automatic: saddle / lower peak at or below which two maxima are two rooms, (0, 1]
  double min_persistence = 3.0;  ///< automatic: ... and the lower peak rises at least this above the saddle (px), >= 0
  double min_area = 400.0;       ///< smaller segments join a neighbour; isolated ones are dropped (px^2), >= 0
  double min_width = 6.0;        ///< so do segments without a free disk of this diameter (px), >= 0
  double speck_area = 16.0;      ///< obstacle blobs smaller than this do not shape the distance transform (px^2), >= 0
  double furniture_size = 20.0;  ///< nor do blobs clear of the map's border and of the walls (not joined to them)
                                 ///< whose extent (largest width over four directions) is at most this: furniture,
                                 ///< pillars (px); 0: none, >= 0
  double door_thickness = 2.0;   ///< thickness of the barrier drawn across a door (px), >= 1
  double door_extension = 3.0;   ///< the barrier extends this much beyond each side of the opening (px), >= 0
  double max_opening = 0.0;      ///< with room tags: gaps of at most this length between wall pieces on a wall
                                 ///< line close the rooms the tags flood (px); 0: none, >= 0
  double opening_band = 1.0;     ///< a wall pixel is on a line when within this distance of it (px), >= 0
  double min_wall_piece = 8.0;   ///< a wall piece along a line is at least this long (px); shorter runs of wall
                                 ///< pixels support an opening only where a wall ends on the line, >= 0
  double passage_side_weight = 0.5; ///< with room tags: an elongated untagged piece (a corridor) joins through its
                                    ///< ends rather than its sides; its side connections count this much of their
                                    ///< openness, (0, 1]
};

/** \brief One area. */
struct AreaInfo {
  int id = 0;                 ///< 1..N, the value in the label image
  int tag = -1;               ///< index of the room tag that seeded it (-1: found automatically)
  int pixels = 0;
  double peak_col = 0, peak_row = 0;  ///< the area's most open point (maximum of the distance transform)
  double peak_distance = 0;           ///< distance to the nearest obstacle there (px)
};

/** \brief The segmentation. */
struct AreaResult {
  std::vector<int32_t> labels;  ///< per pixel: area id, 0 = not free (or an isolated free speck or sliver)
  std::vector<float> distance;  ///< per pixel: distance transform of free space (px)
  std::vector<uint8_t> barrier; ///< per pixel: 1 where a door barrier was drawn
  std::vector<uint8_t> opening; ///< per pixel: 1 on a gap between wall pieces of a wall line (see wallOpenings)
  std::vector<AreaInfo> areas;
  long long unassigned_free = 0;  ///< free pixels left out (isolated specks and slivers)
};

/** \brief The openings of the walls: along every wall line, each run of free pixels between two wall pieces on
 *  the line (pieces of wall along it, at least min_wall_piece long, or walls that end on it: at least
 *  min_wall_piece on one side of the line and less than half that on the other; not walls it merely crosses),
 *  at most max_opening long and with no unknown pixel, drawn as an 8-connected segment (so it cuts every
 *  4-connected path) joined to the wall pieces at its ends.
 *  A door, the mouth of a cubicle or of a room open onto a corridor: a gap in the line of a wall; but also a
 *  line across a corridor between aligned walls, which segmentAreas joins back (see there).
 *  Returns a mask (1 = opening) of the grid's size; empty lines or max_opening 0 give no opening. */
std::vector<uint8_t> wallOpenings(const OccupancyGrid& grid, const WallResult& walls, const AreaParams& params);

/** \brief Segments free space. With room tags and walls (and max_opening > 0), one room per tag:
 *  - regions: free space with the wall openings closed (compartments), split where a door-like saddle
 *    separates two maxima of the distance (the automatic markers' rule); each tag's marker seeds its region;
 *  - untagged regions that meet without a door (saddle / wider peak above door_ratio) are one piece;
 *  - pieces join along their most open connections first (width, capped by the narrower side, over the
 *    wider side's width; an opening's width is the distance on it), never two tags into one area: a
 *    watershed on the graph of pieces seeded by the tags. An elongated untagged piece (a corridor) counts
 *    its connections along its sides at passage_side_weight: a passage goes on through its ends, and the
 *    rooms along it open onto its sides. Pieces that reach no tag stay areas of their own.
 *  \throws GridMapError on invalid parameters or a tag outside free space. */
AreaResult segmentAreas(const OccupancyGrid& grid, const std::vector<RoomTag>& tags,
                        const std::vector<DoorSpec>& doors, bool automatic, const AreaParams& params,
                        const WallResult* walls = nullptr);

}  // namespace gridmap
}  // namespace knowbot
