/*  Qualitative spatial reasoning and grounding (thesis §3.4.4).

    A description is parsed from its tokens (atoms: user words are data, never goals) by the grammar
    below into np(Quant, Mods, Head, Rel), nested to the right ("the cabinet on the left of the desk
    in the kitchen" is cabinet left_of (desk in kitchen)), and grounded on the centroids of the
    instances' cells:

      near        d < t_near            far           d >= t_near
      next_to     d < t_next            not_next_to   d >= t_next
      nearest     the least d           furthest      the greatest d
      front, left, behind, right: cone-based (half-angle `cone`, within t_direction) around the
          reference's intrinsic front theta, rotating clockwise: left is theta - pi/2 (the left of a
          person standing in front of the object, facing it), behind theta + pi, right theta + pi/2
      in          the instance lies in the area (or shares a cell with the reference object)
      on, under   shares a cell with the reference, or d < t_next
*/
:- module(kb_spatial, [parse_description/4, ground/4, relation_names/1, starts_relation/1]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(assoc)).
:- use_module(domain).
:- use_module(world_knowledge).

relation_names([near, next_to, nearest, far, not_next_to, furthest, front, behind, left, right,
                in, on, under]).

% ---- the grammar ---------------------------------------------------------------------------------

%!  parse_description(+KB, +Tokens, -NP, -Span) is semidet.
%   The longest noun phrase, starting as early as possible (the built-in extractor: "go to the socket
%   near the door" grounds "the socket near the door"). Span = Start-End (token indices, End excl.).
parse_description(KB, Tokens, NP, Start-End) :-
    length(Tokens, Len),
    best_parse(KB, Tokens, 0, Len, none, Best),
    Best = best(Used, Start, NP),
    End is Start + Used.

%   Starts in order; a start cannot beat the best so far once fewer tokens remain than it used.
best_parse(_, _, S, Len, Best0, Best) :-
    Best0 = best(U0, _, _), Len - S =< U0, !, Best = Best0.
best_parse(_, [], _, _, Best0, Best) :- !, Best0 \== none, Best = Best0.
best_parse(KB, Tokens, S, Len, Best0, Best) :-
    (   findall(RL-P, ( phrase(np(KB, P), Tokens, Rest), length(Rest, RL) ), Ps), Ps \== []
    ->  keysort(Ps, [RL-P|_]), U is Len - S - RL,
        (   U > 0, ( Best0 == none -> true ; Best0 = best(U0, _, _), U > U0 )
        ->  Best1 = best(U, S, P) ; Best1 = Best0 )
    ;   Best1 = Best0 ),
    Tokens = [_|Tokens1], S1 is S + 1,
    best_parse(KB, Tokens1, S1, Len, Best1, Best).

np(KB, np(Q, Mods, Head, Rel)) -->
    det(Q), mods(KB, Mods, Sup), head(KB, Head0), compound(KB, Head0, Head, Area),
    rel_part(KB, Sup, Rel0),
    { Area == none -> Rel = Rel0
    ; Rel0 == none -> Rel = rel(in, np(the, [], Area, none))
    ; Rel = Rel0 }.

%   "the kitchen fridge" is the fridge in the kitchen: an area name before an object name.
compound(KB, Area, Head, Area) --> { area_head(KB, Area) }, head(KB, Head), { \+ area_head(KB, Head) }.
compound(_, Head, Head, none) --> [].

area_head(KB, labels(Ls)) :- forall(member(L, Ls), ( KB:inst(L, C), top_class(KB, C, 'Area') )).
area_head(KB, concepts(Cs)) :- forall(member(C, Cs), top_class(KB, C, 'Area')).

det(any) --> [any].
det(any) --> [a].
det(any) --> [an].
det(any) --> [some].
det(any) --> [one].
det(the) --> [the].
det(the) --> [this].
det(the) --> [that].
det(the) --> [my].
det(the) --> [].

%   Modifiers: words before the head that are not names, relations or determiners; a superlative
%   ("the nearest socket to the door") becomes the relation.
mods(KB, Mods, Sup) --> [W], { superlative(W, S) }, !, mods(KB, Mods, S0), { S0 == none -> Sup = S ; Sup = S0 }.
mods(KB, [W|Ms], Sup) --> [W], { modifier_word(KB, W) }, mods(KB, Ms, Sup).
mods(_, [], none) --> [].

superlative(nearest, nearest). superlative(closest, nearest).
superlative(furthest, furthest). superlative(farthest, furthest).

modifier_word(KB, W) :-
    \+ stop_word(W), \+ command_word(W), \+ head_start(KB, W), \+ relation_start(W).

head_start(KB, W) :- ( KB:label_lex(W, _, _) -> true ; KB:lexv(W, _, _) -> true ).
relation_start(W) :- rel_first(W, _, _), !.

%!  starts_relation(+Tokens) is semidet.
%   Tokens begin with a whole relation phrase ("near", "on the left of").
starts_relation(Ts) :- phrase(( filler, rel_phrase(_) ), Ts, _), !.

stop_word(the).
stop_word(a).
stop_word(an).
stop_word(any).
stop_word(some).
stop_word(this).
stop_word(that).
stop_word(my).
stop_word(of).
stop_word(to).
stop_word(from).
stop_word(and).
stop_word(is).
stop_word(which).
stop_word(located).
stop_word(placed).
stop_word(situated).
stop_word(standing).
stop_word(one).
stop_word(it).
stop_word('\'s').

%   Words of commands and politeness, never modifiers of a noun.
command_word(go). command_word(move). command_word(reach). command_word(bring). command_word(take). command_word(find). command_word(get). command_word(navigate). command_word(come). command_word(please). command_word(could). command_word(would). command_word(can). command_word(will). command_word(you). command_word(me). command_word(i). command_word(we). command_word(us). command_word(let). command_word(lets). command_word(want). command_word(need). command_word(show). command_word(point). command_word(look). command_word(turn). command_word(follow). command_word(drive). command_word(walk). command_word(approach). command_word(stop). command_word(then). command_word(now). command_word(there). command_word(here). command_word(up). command_word(down). command_word(toward). command_word(towards). command_word(or). command_word(with). command_word(for). command_word(kindly). command_word(robot). command_word(hey). command_word(ok). command_word(okay). command_word(so). command_word(just). command_word(again). command_word(also). command_word(too). command_word(be). command_word(are). command_word(am). command_word(was). command_word(where). command_word(what). command_word(fetch). command_word(carry). command_word(deliver). command_word(put). command_word(place). command_word(leave). command_word(grab). command_word(pick). command_word(give). command_word(hand). command_word(remember). command_word(memorize). command_word(forget).

head(KB, labels(Ls)) --> label_phrase(KB, Ls).
head(KB, concepts(Cs)) --> concept_phrase(KB, Cs).
head(_, one) --> [one].
head(_, one) --> [it].

label_phrase(KB, Ls, [F|Ts], Rest) :-
    findall(N-(L-R), ( KB:label_lex(F, Ws, L), append(Ws, R, Ts), length(Ws, N) ), Xs),
    Xs \== [], pairs_keys(Xs, Ns), max_list(Ns, N),
    findall(L, member(N-(L-_), Xs), Ls0), sort(Ls0, Ls),
    once(member(N-(_-Rest), Xs)).

concept_phrase(KB, Cs, Ts, Rest) :- lex_match(KB, Ts, Cs, Rest).

rel_part(KB, none, Rel) --> filler, rel_phrase(R), np(KB, Ref), { Rel = rel(R, Ref) }.
rel_part(_, none, rel(R, robot)) --> filler, robot_direction(R), !.
rel_part(_, none, none) --> [].
rel_part(KB, S, rel(S, Ref)) --> { S \== none }, filler, ( [to] ; [from] ), np(KB, Ref).
rel_part(_, S, rel(S, robot)) --> { S \== none }, [].

robot_direction(R) --> ( [on] ; [to] ; [at] ), ( [your] ; [the] ), side(R), opt_side, \+ [of].
robot_direction(front) --> [in, front, of, you].
robot_direction(behind) --> [behind, you].
side(left) --> [left].
side(right) --> [right].
opt_side --> [side], !.
opt_side --> [hand, side], !.
opt_side --> [].

filler --> [that, is], !.
filler --> [which, is], !.
filler --> [that, 's'], !.
filler --> [located], !.
filler --> [placed], !.
filler --> [situated], !.
filler --> [standing], !.
filler --> [].

rel_phrase(R, [W|S0], S) :- rel_first(W, Ws, R), append(Ws, S, S0).

:- dynamic rel_first/3.
%   rel_phrase/2 indexed on its first word (built when the module loads).
index_relations :-
    retractall(rel_first(_, _, _)),
    forall(rel_phrase([W|Ws], R), assertz(rel_first(W, Ws, R))).
:- initialization(index_relations).

%   Longer phrases first (the grammar takes the first that fits the rest).
rel_phrase([on, the, left, hand, side, of], left).
rel_phrase([on, the, right, hand, side, of], right).
rel_phrase([on, the, left, side, of], left).
rel_phrase([on, the, right, side, of], right).
rel_phrase([to, the, left, side, of], left).
rel_phrase([to, the, right, side, of], right).
rel_phrase([in, the, vicinity, of], near).
rel_phrase([on, the, left, of], left).
rel_phrase([on, the, right, of], right).
rel_phrase([to, the, left, of], left).
rel_phrase([to, the, right, of], right).
rel_phrase([at, the, left, of], left).
rel_phrase([at, the, right, of], right).
rel_phrase([at, the, back, of], behind).
rel_phrase([in, front, of], front).
rel_phrase([right, in, front, of], front).
rel_phrase([in, back, of], behind).
rel_phrase([far, away, from], far).
rel_phrase([furthest, away, from], furthest).
rel_phrase([most, distant, from], furthest).
rel_phrase([right, next, to], next_to).
rel_phrase([not, next, to], not_next_to).
rel_phrase([not, close, to], far).
rel_phrase([not, far, from], near).
rel_phrase([on, top, of], on).
rel_phrase([left, of], left).
rel_phrase([right, of], right).
rel_phrase([back, of], behind).
rel_phrase([next, to], next_to).
rel_phrase([adjacent, to], next_to).
rel_phrase([close, to], near).
rel_phrase([closer, to], near).
rel_phrase([near, to], near).
rel_phrase([nearest, to], nearest).
rel_phrase([closest, to], nearest).
rel_phrase([far, from], far).
rel_phrase([away, from], far).
rel_phrase([distant, from], far).
rel_phrase([furthest, from], furthest).
rel_phrase([farthest, from], furthest).
rel_phrase([not, near], far).
rel_phrase([near], near).
rel_phrase([nearby], near).
rel_phrase([beside], near).
rel_phrase([by], near).
rel_phrase([around], near).
rel_phrase([alongside], next_to).
rel_phrase([nearest], nearest).
rel_phrase([closest], nearest).
rel_phrase([behind], behind).
rel_phrase([facing], front).
rel_phrase([inside], in).
rel_phrase([within], in).
rel_phrase([into], in).
rel_phrase([in], in).
rel_phrase([at], in).
rel_phrase([on], on).
rel_phrase([of], in).
rel_phrase([from], in).
rel_phrase([above], on).
rel_phrase([over], on).
rel_phrase([under], under).
rel_phrase([underneath], under).
rel_phrase([below], under).
rel_phrase([beneath], under).

% ---- grounding -----------------------------------------------------------------------------------

%!  ground(+KB, +NP, +Opts, -Result) is det.
%   Opts: dict with t_near, t_next, t_direction, cone, qsr (bool), robot ([X,Y] or null),
%   among (labels or null). Result: dict status (ok | none | multi), entities, concepts, relation,
%   reference, unknown_words, any, usual_location.
ground(KB, NP, Opts, Result) :-
    eval(KB, Opts, NP, Cands0, Info),
    NP = np(Q, _, _, _),
    sort(Cands0, Cands),
    (   Cands = [E]
    ->  Status = ok, Ents = [E], Any = false
    ;   Cands == []
    ->  Status = none, Ents = [], Any = false
    ;   Q == any, robot_xy(KB, Opts, RX, RY)
    ->  closest(KB, RX, RY, Cands, E), Status = ok, Ents = [E], Any = true
    ;   Status = multi, Ents = Cands, Any = false ),
    (   Status == none -> usual_location(KB, Info.concepts, Usual) ; Usual = null ),
    Result = Info.put(_{status: Status, entities: Ents, any: Any, usual_location: Usual}).

robot_xy(_, Opts, X, Y) :- Opts.robot = [X, Y|_], !.
robot_xy(KB, _, X, Y) :- KB:robot(X, Y, _).
robot_theta(_, Opts, T) :- Opts.robot = [_, _, T], !.
robot_theta(KB, _, T) :- KB:robot(_, _, T), !.
robot_theta(_, _, 0.0).

%   The robot's own left is theta + pi/2 (its intrinsic frame).
robot_relative(KB, O, Dir, RX, RY, RT, L) :-
    direction_offset(Dir, Off0), Off is -Off0,
    KB:centroid(L, LX, LY), DX is LX - RX, DY is LY - RY,
    D is sqrt(DX*DX + DY*DY), D > 1.0e-9,
    Phi is atan2(DY, DX) - (RT + Off), angle_diff(Phi, A), abs(A) =< O.cone.

closest(KB, X, Y, Ls, Best) :- superlative_to_point(KB, nearest, X, Y, Ls, [Best]).

eval(KB, Opts, np(_, Mods, Head, Rel), Cands, Info) :-
    head_cands(KB, Opts, Head, C0, Concepts, Basis0),
    mods_filter(KB, Mods, C0, C1, Unknown),
    (   Basis0 == none -> Basis = none
    ;   Mods == [], \+ is_list(Opts.among) -> Basis = exact(Basis0)
    ;   Basis = filtered(Basis0) ),
    (   Rel == none
    ->  Cands = C1, RelName = null, RefLs = null, Unknown2 = []
    ;   Rel = rel(R, robot)
    ->  RelName = R, RefLs = [robot],
        (   robot_xy(KB, Opts, RX, RY) -> true
        ;   format(string(M), "\"~w\" without a reference is relative to the robot: it needs the robot's position", [R]),
            kb_error(M, robot) ),
        (   Opts.qsr \== true -> Cands = C1
        ;   superlative(_, R) -> superlative_to_point(KB, R, RX, RY, C1, Cands)
        ;   robot_theta(KB, Opts, RT),
            include([L]>>robot_relative(KB, Opts, R, RX, RY, RT, L), C1, Cands) ),
        Unknown2 = []
    ;   Rel = rel(R, RefNP),
        eval(KB, Opts.put(among, null), RefNP, Refs0, RefInfo),
        sort(Refs0, Refs),
        RelName = R, RefLs = Refs,
        Unknown2 = RefInfo.unknown_words,
        (   Opts.qsr == true -> apply_rel(KB, Opts, R, Basis, C1, Refs, Cands) ; Cands = C1 ) ),
    append(Unknown, Unknown2, Unk),
    Info = _{concepts: Concepts, relation: RelName, reference: RefLs, unknown_words: Unk}.

%   The candidates of a head, the concepts it names, and the Basis: the concepts whose instances
%   (with their descendants') the candidates are drawn from, or none.
head_cands(_, Opts, one, Cands, [], none) :- !,
    (   is_list(Opts.among) -> maplist([S, A]>>atom_string(A, S), Opts.among, Cands)
    ;   kb_error("\"the one\" needs the candidates of the previous question", description) ).
head_cands(KB, _, labels(Ls), Ls, Cs, none) :- !,
    findall(C, ( member(L, Ls), KB:inst(L, C) ), Cs0), sort(Cs0, Cs).
head_cands(KB, Opts, concepts(Cs), Cands, Cs, Basis) :-
    findall(L, ( member(C, Cs), concept_instances(KB, C, Ls), member(L, Ls) ), L0),
    (   L0 == []     % "book cabinet" finds a cabinet: the nearest non-abstract ancestor
    ->  findall(A, ( member(C, Cs), generic_fallback(KB, C, A) ), As0), sort(As0, Basis),
        findall(L, ( member(A, Basis), concept_instances(KB, A, Ls), member(L, Ls) ), L1)
    ;   L1 = L0, Basis = Cs ),
    (   is_list(Opts.among), Opts.among \== []
    ->  maplist([S, A]>>atom_string(A, S), Opts.among, Am), include([L]>>memberchk(L, Am), L1, L2)
    ;   L2 = L1 ),
    sort(L2, Cands).

%   Modifiers keep the candidates that have the value ("the red cabinet": colour red); a word that is
%   no instance's value is reported as unknown when no candidate has it.
mods_filter(_, [], Cs, Cs, []).
mods_filter(KB, [M|Ms], Cs0, Cs, Unknown) :-
    atom_string(M, MS),
    include([L]>>( KB:prop(L, _, V), value_matches(V, MS) ), Cs0, Cs1),
    (   Cs1 == [], \+ ( KB:prop(_, _, V), value_matches(V, MS) )
    ->  Unknown = [M|U], Cs2 = Cs0
    ;   Unknown = U, Cs2 = Cs1 ),
    mods_filter(KB, Ms, Cs2, Cs, U).

value_matches(V, S) :- string(V), !, string_lower(V, S).
value_matches(V, S) :- atom(V), atom_string(V, S0), string_lower(S0, S).

% ---- relations -------------------------------------------------------------------------------------

apply_rel(_, _, _, _, _, [], []) :- !.
apply_rel(KB, _, R, _, Cands, Refs, Out) :-
    superlative(_, R), !,
    findall(L, ( member(Ref, Refs), KB:centroid(Ref, RX, RY),
                 exclude(==(Ref), Cands, Cs), Cs \== [],
                 superlative_to_point(KB, R, RX, RY, Cs, [L]) ), Out0),
    sort(Out0, Out).
apply_rel(KB, Opts, in, Basis, Cands, Refs, Out) :-
    % without a map an object's area is only the nearest area's centre: when no candidate is
    % nearest to the area named, the one closest to it is meant ("the television in the living room")
    Refs = [Ref], KB:inst(Ref, C), top_class(KB, C, 'Area'),
    \+ ( member(L, Cands), ( KB:inst_area(L, _) ; KB:occ(L, _) ) ), !,
    apply_rel_(KB, Opts, in, Basis, Cands, Refs, Out0),
    (   Out0 \== [] -> Out = Out0
    ;   KB:centroid(Ref, X, Y), superlative_to_point(KB, nearest, X, Y, Cands, Out) ).
apply_rel(KB, Opts, R, Basis, Cands, Refs, Out) :-
    apply_rel_(KB, Opts, R, Basis, Cands, Refs, Out).

apply_rel_(KB, Opts, R, Basis, Cands, Refs, Out) :-
    length(Cands, NC), length(Refs, NR),
    (   NC * NR > 200, bounded(R, Opts, T)
    ->  % each reference against the candidates in the buckets around it (of the basis concepts)
        (   Basis = exact(Bs)      % the candidates are all the instances of Bs: no set needed
        ->  findall(L, ( member(Ref, Refs), near_bucket(KB, Ref, T, Bs, L),
                         L \== Ref, holds(KB, Opts, R, L, Ref) ), Out0)
        ;   pairs_to_set(Cands, Set), ( Basis = filtered(Bs) -> true ; Bs = none ),
            findall(L, ( member(Ref, Refs), near_bucket(KB, Ref, T, Bs, L), get_assoc(L, Set, _),
                         L \== Ref, holds(KB, Opts, R, L, Ref) ), Out0) )
    ;   findall(L, ( member(L, Cands), member(Ref, Refs), L \== Ref, holds(KB, Opts, R, L, Ref) ), Out0) ),
    sort(Out0, Out).

pairs_to_set(Ls, Set) :- findall(L-t, member(L, Ls), Ps), sort(Ps, S), list_to_assoc(S, Set).

bounded(near, O, O.t_near).
bounded(next_to, O, O.t_next).
bounded(on, O, O.t_next).
bounded(under, O, O.t_next).
bounded(front, O, O.t_direction).
bounded(behind, O, O.t_direction).
bounded(left, O, O.t_direction).
bounded(right, O, O.t_direction).

%   The instances in the buckets within T of a reference (each bucket is bucket_size/1 wide).
%   Only the buckets the disk of radius T around the reference touches.
near_bucket(KB, Ref, T, Basis, L) :-
    bucket_size(B),
    KB:centroid(Ref, X, Y),
    BX0 is floor((X - T) / B), BX1 is floor((X + T) / B),
    BY0 is floor((Y - T) / B), BY1 is floor((Y + T) / B),
    between(BX0, BX1, BX), between(BY0, BY1, BY),
    bucket_key_ij(BX, BY, Key),
    (   Basis == none -> KB:bucket(Key, L) ; member(C, Basis), KB:cbucket(Key, C, L) ).

superlative_to_point(KB, R, X, Y, Cs, [Best]) :-
    Cs \== [], !,
    findall(D-L, ( member(L, Cs), KB:centroid(L, LX, LY), D is (LX-X)**2 + (LY-Y)**2 ), Ps),
    keysort(Ps, Sorted),
    (   R == nearest -> Sorted = [_-Best|_] ; last(Sorted, _-Best) ).
superlative_to_point(_, _, _, _, [], []).

dist(KB, A, B, D) :-
    KB:centroid(A, AX, AY), KB:centroid(B, BX, BY),
    D is sqrt((AX-BX)**2 + (AY-BY)**2).

holds(KB, O, near, L, Ref) :- dist(KB, L, Ref, D), D < O.t_near.
holds(KB, O, next_to, L, Ref) :- dist(KB, L, Ref, D), D < O.t_next.
holds(KB, O, far, L, Ref) :- dist(KB, L, Ref, D), D >= O.t_near.
holds(KB, O, not_next_to, L, Ref) :- dist(KB, L, Ref, D), D >= O.t_next.
holds(KB, O, Dir, L, Ref) :-
    direction_offset(Dir, Off), !,
    KB:centroid(L, LX, LY), KB:centroid(Ref, RX, RY),
    front(KB, O, Ref, RX, RY, Theta),
    (   Theta == none
    ->  holds(KB, O, near, L, Ref)      % no front and no viewer: the weaker reading
    ;   direction_holds(O, Off, Theta, LX, LY, RX, RY) ).

holds(KB, O, in, L, Ref) :-
    (   KB:inst(Ref, C), top_class(KB, C, 'Area')
    ->  (   KB:inst_area(L, Ref) -> true
        ;   KB:inst_area(L, _) -> fail
        ;   \+ KB:occ(L, _), nearest_area(KB, L, Ref) -> true     % no map: the nearest area
        ;   co_located(KB, O, L, Ref) )
    ;   co_located(KB, O, L, Ref) ).
holds(KB, O, on, L, Ref) :- co_located(KB, O, L, Ref).
holds(KB, O, under, L, Ref) :- co_located(KB, O, L, Ref).

nearest_area(KB, L, A) :-
    KB:centroid(L, X, Y),
    findall(D-A1, ( KB:inst(A1, C), top_class(KB, C, 'Area'), A1 \== L, KB:centroid(A1, AX, AY),
                    D is (AX-X)**2 + (AY-Y)**2 ), Ps),
    keysort(Ps, [_-A|_]).

%   The reference's intrinsic front; without one, the side facing the robot (a deictic frame).
front(KB, _, Ref, _, _, T) :- KB:pose(Ref, _, _, T), number(T), !.
front(KB, O, _, RX, RY, T) :- robot_xy(KB, O, VX, VY), !, T is atan2(VY - RY, VX - RX).
front(_, _, _, _, _, none).

direction_holds(O, Off, Theta, LX, LY, RX, RY) :-
    DX is LX - RX, DY is LY - RY, D is sqrt(DX*DX + DY*DY),
    D > 1.0e-9, D < O.t_direction,
    Phi is atan2(DY, DX) - (Theta + Off),
    angle_diff(Phi, A), abs(A) =< O.cone.

co_located(KB, _, L, Ref) :- KB:occ(L, C), KB:occ(Ref, C), !.
co_located(KB, O, L, Ref) :- dist(KB, L, Ref, D), D < O.t_next.

direction_offset(front, 0.0).
direction_offset(left, Off) :- Off is -pi / 2.
direction_offset(behind, Off) :- Off is pi.
direction_offset(right, Off) :- Off is pi / 2.

angle_diff(A, D) :- D0 is A - 2*pi*round(A / (2*pi)), D = D0.

%   NONE with domain knowledge: where such a thing usually is, and the areas of that kind here.
usual_location(KB, Concepts, U) :-
    (   member(C, Concepts), KB:anc(C, A), KB:usually_in(A, Area)
    ->  concept_instances(KB, Area, Ls),
        U = _{concept: Area, areas: Ls}
    ;   U = null ).
