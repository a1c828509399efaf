/*  The schema of the world facts that `knowbot map build` writes to world.pl (knowbot.maps.prolog).

    Coordinates are map-frame metres, angles radians. Cells are c<N>, areas a<N>, graph nodes n<N>;
    labels and concepts are quoted atoms. Load a world.pl with load_world/1 below, or consult it.
*/
:- module(semantic_map, [load_world/1, cell_of_object/2, area_of_cell/2, neighbours/2]).

:- dynamic user:map_info/2, user:cell/7, user:cell_occupancy/4, user:connect/2, user:area/3,
           user:cell_area/2, user:door/6, user:object/9, user:object_cell/2, user:object_ref_cell/2,
           user:node/5, user:node_area/2, user:edge/4.

%!  load_world(+File) is det.
%   Consults a world.pl written by `knowbot map build` into module user.
load_world(File) :-
    must_be(atom, File),
    user:consult(File).

%!  cell_of_object(?Label, ?Cell) is nondet.
%   Cell is the reference cell of the object Label (the cell of its centre).
cell_of_object(Label, Cell) :- user:object_ref_cell(Label, Cell).

%!  area_of_cell(?Cell, ?Area) is nondet.
area_of_cell(Cell, Area) :- user:cell_area(Cell, Area).

%!  neighbours(+Cell, -Cells) is det.
%   Cells connected to Cell through free space.
neighbours(Cell, Cells) :- findall(C, user:connect(Cell, C), Cells).
