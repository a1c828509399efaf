/*  World knowledge (thesis §3.2.2, §3.3.3, §3.4.3): the semantic map of this building and the
    instance signatures, held per knowledge base in its module KB, and their maintenance
    (memorize, forget, update). Every update runs inside transaction/1: when it fails or raises,
    the knowledge base is exactly as before.

    Instance facts in KB:
      inst(Label, Concept)      cinst(Concept, Label)        generated(Label)
      pose(Label, X, Y, Theta)  (Theta = none when unknown)   centroid(Label, X, Y)
      prop(Label, Key, Value)   occ(Label, Cell)   cell_inst(Cell, Label)   inst_area(Label, Area)
      label_lex(First, Rest, Label)   bucket(Key, Label)   cbucket(Key, ConceptOrAncestor, Label)
    Map facts in KB (from the semantic map's world.pl, read as data):
      map_cell(Cell, X, Y, W, H)  map_cell_area(Cell, AreaId)  map_area(AreaId, Label, Concept)
      map_connect(C1, C2)  map_node(N, Kind, X, Y, Cell)  map_node_area(N, A)  map_edge(N1, N2, B, Len)
      map_info(Key, Value)
*/
:- module(kb_world,
          [ world_declare/1, world_load_map/3, world_add_instance/3, memorize/3, forget/2, bucket_key_ij/3,
            update_pose/3, instance_doc/3, dump_world/2, restore_world/2, bucket_size/1 ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(domain).

bucket_size(3.0).

%!  bucket_key(+X, +Y, -Key) is det.
%   Instances are hashed into square buckets (bucket_size/1 wide) for the spatial relations; one
%   integer key, so the lookup is first-argument indexed.
bucket_key(X, Y, Key) :-
    bucket_size(B), BX is floor(X / B), BY is floor(Y / B), bucket_key_ij(BX, BY, Key).
bucket_key_ij(BX, BY, Key) :- Key is BX * 1000003 + BY.

world_declare(KB) :-
    forall(member(P, [inst/2, cinst/2, generated/1, pose/4, centroid/3, prop/3, occ/2, cell_inst/2,
                      inst_area/2, label_lex/3, inst_word/2, bucket/2, cbucket/3, robot/3, seq/2, param/2,
                      map_cell/5, map_cell_area/2, map_area/3, map_connect/2, map_node/5,
                      map_node_area/2, map_edge/4, map_info/2, map_door/6]),
           dynamic(KB:P)).

% ---- the semantic map ----------------------------------------------------------------------------

%!  world_load_map(+KB, +Text, +Source) is det.
%   Reads a world.pl (as written by `knowbot map build`) from Text as data: only its fact forms are
%   accepted; anything else names the source and the line.
world_load_map(KB, Text, Source) :-
    setup_call_cleanup(open_string(Text, S),
                       read_map_terms(S, Source, Terms),
                       close(S)),
    retract_map(KB),
    forall(member(T, Terms), add_map_term(KB, T)).

retract_map(KB) :-
    forall(member(F/N, [map_cell/5, map_cell_area/2, map_area/3, map_connect/2, map_node/5,
                        map_node_area/2, map_edge/4, map_info/2, map_door/6]),
           ( functor(H, F, N), retractall(KB:H) )).

read_map_terms(S, Source, Terms) :-
    catch(read_term(S, T, [syntax_errors(error), term_position(P)]), E, map_syntax(E, Source)),
    (   T == end_of_file -> Terms = []
    ;   stream_position_data(line_count, P, Line),
        (   map_form(T) -> Terms = [T|More]
        ;   format(string(M), "~w:~w: not a semantic map fact: ~q", [Source, Line, T]),
            kb_error(M, map) ),
        read_map_terms(S, Source, More) ).

map_syntax(error(syntax_error(What), stream(_, Line, _, _)), Source) :- !,
    format(string(M), "~w:~w: syntax error: ~w", [Source, Line, What]), kb_error(M, map).
map_syntax(E, _) :- throw(E).

map_form((:- encoding(_))).
map_form((:- discontiguous _)).
map_form(map_info(K, _)) :- atom(K).
map_form(cell(C, I, J, X, Y, W, H)) :- atom(C), integer(I), integer(J), maplist(number, [X, Y, W, H]).
map_form(cell_occupancy(C, _, _, _)) :- atom(C).
map_form(connect(A, B)) :- atom(A), atom(B).
map_form(area(A, L, C)) :- atom(A), atom(L), atom(C).
map_form(cell_area(C, A)) :- atom(C), atom(A).
map_form(door(L, C, X, Y, T, W)) :- atom(L), atom(C), maplist(number, [X, Y, T, W]).
map_form(object(L, C, X, Y, T, _, _, _, _)) :- atom(L), atom(C), maplist(number, [X, Y, T]).
map_form(object_cell(L, C)) :- atom(L), atom(C).
map_form(object_ref_cell(L, C)) :- atom(L), atom(C).
map_form(node(N, K, X, Y, _)) :- atom(N), atom(K), number(X), number(Y).
map_form(node_area(N, A)) :- atom(N), atom(A).
map_form(edge(A, B, K, L)) :- atom(A), atom(B), atom(K), number(L).

add_map_term(_, (:- _)) :- !.
add_map_term(KB, map_info(K, V)) :- !, assertz(KB:map_info(K, V)).
add_map_term(KB, cell(C, _, _, X, Y, W, H)) :- !, assertz(KB:map_cell(C, X, Y, W, H)).
add_map_term(KB, connect(A, B)) :- !, assertz(KB:map_connect(A, B)).
add_map_term(KB, area(A, L, C)) :- !, assertz(KB:map_area(A, L, C)).
add_map_term(KB, cell_area(C, A)) :- !, assertz(KB:map_cell_area(C, A)).
add_map_term(KB, door(L, C, X, Y, T, W)) :- !, assertz(KB:map_door(L, C, X, Y, T, W)).
add_map_term(KB, node(N, K, X, Y, C)) :- !, assertz(KB:map_node(N, K, X, Y, C)).
add_map_term(KB, node_area(N, A)) :- !, assertz(KB:map_node_area(N, A)).
add_map_term(KB, edge(A, B, K, L)) :- !, assertz(KB:map_edge(A, B, K, L)).
add_map_term(_, _).   % objects, object cells, occupancy: the instances come through memorize

% ---- instances -----------------------------------------------------------------------------------

%!  world_add_instance(+KB, +Spec, -Label) is det.
%   Adds an instance without conflict checks (the world file, a restore). Spec is a dict:
%   label, concept, x, y, theta (or null), cells (list), props (dict), generated (bool).
world_add_instance(KB, Spec, Label) :-
    Label = Spec.label,
    C = Spec.concept,
    check_concept(KB, C, concept),
    (   KB:inst(Label, C0)
    ->  format(string(M), "the label ~w is already used for a ~w", [Label, C0]), kb_error(M, label)
    ;   true ),
    assert_instance(KB, Label, C, Spec).

check_concept(KB, C, Field) :-
    (   atom(C), KB:concept(C) -> true
    ;   format(string(M), "unknown concept ~w (not in the domain knowledge)", [C]), kb_error(M, Field) ).

assert_instance(KB, Label, C, Spec) :-
    X = Spec.x, Y = Spec.y,
    ( get_dict(theta, Spec, T0), number(T0) -> Theta = T0 ; Theta = none ),
    ( get_dict(cells, Spec, Cells0) -> true ; Cells0 = [] ),
    include([Cell]>>(KB:map_cell(Cell, _, _, _, _)), Cells0, Cells),
    assertz(KB:inst(Label, C)), assertz(KB:cinst(C, Label)),
    assertz(KB:pose(Label, X, Y, Theta)),
    (   get_dict(generated, Spec, true) -> assertz(KB:generated(Label)) ; true ),
    forall(member(Cell, Cells), ( assertz(KB:occ(Label, Cell)), assertz(KB:cell_inst(Cell, Label)) )),
    place(KB, Label, X, Y, Cells),
    (   get_dict(props, Spec, Props) -> true ; Props = _{} ),
    forall(get_dict(K, Props, V), ( V == null -> true ; assertz(KB:prop(Label, K, V)) )),
    (   KB:inst_area(Label, _) -> true
    ;   get_dict(area, Spec, Area), atom(Area), Area \== null -> assertz(KB:inst_area(Label, Area))
    ;   true ),
    label_words(KB, Label),
    (   get_dict(words, Spec, Words), is_list(Words)
    ->  forall(member(W, Words), ( assertz(KB:inst_word(Label, W)), add_label_word(KB, W, Label) ))
    ;   true ).

add_label_word(KB, W, Label) :-
    text_tokens(W, [F|R]), !,
    ( KB:label_lex(F, R, Label) -> true ; assertz(KB:label_lex(F, R, Label)) ).
add_label_word(_, _, _).

%   The centroid of the instance's cells (thesis: centroid(C_Loc)), or its position without cells;
%   its area: the area most of its cells belong to, else the area of the cell under its centre.
place(KB, Label, X, Y, Cells) :-
    (   Cells \== []
    ->  findall(CX-CY, ( member(C, Cells), KB:map_cell(C, CX, CY, _, _) ), XY),
        pairs_keys_values(XY, Xs, Ys), sum_list(Xs, SX), sum_list(Ys, SY), length(XY, N),
        GX is SX / N, GY is SY / N
    ;   GX = X, GY = Y ),
    assertz(KB:centroid(Label, GX, GY)),
    bucket_key(GX, GY, Key),
    assertz(KB:bucket(Key, Label)),
    KB:inst(Label, Concept),
    forall(KB:anc(Concept, Anc), assertz(KB:cbucket(Key, Anc, Label))),
    (   findall(A, ( member(C, Cells), KB:map_cell_area(C, A) ), As), As \== []
    ->  msort(As, S), clumped_counts(S, Counts), max_member(_-Best, Counts),
        area_label(KB, Best, AL), assertz(KB:inst_area(Label, AL))
    ;   true ).

clumped_counts(S, Counts) :- clumped(S, P), maplist([K-N, N-K]>>true, P, Counts).

area_label(KB, A, L) :- ( KB:map_area(A, L, _) -> true ; L = A ).

%   An instance's label is also a name the user can say: "fire_extinguisher1" is
%   "fire extinguisher1", "lab1" is also "lab 1" and, spoken, "lab one" (a recogniser's words are
%   letters only; "room12" is "room twelve", "desk07" "desk zero seven").
label_words(KB, Label) :-
    text_tokens(Label, Ts),
    forall(label_variant(Ts, [F|R]), ( KB:label_lex(F, R, Label) -> true ; assertz(KB:label_lex(F, R, Label)) )).

label_variant(Ts, Ts).
label_variant(Ts, Vs) :- append(Front, [Last], Ts), split_digits(Last, W, D), append(Front, [W, D], Vs).
label_variant(Ts, Vs) :-
    append(Front, [Last], Ts), split_digits(Last, W, D), number_words(D, Ns), append(Front, [W|Ns], Vs).
label_variant(Ts, Vs) :-                % "office_12": "office twelve"
    append(Front, [Last], Ts), Front \== [], atom_codes(Last, Cs), Cs \== [],
    forall(member(C, Cs), code_type(C, digit)), number_words(Last, Ns), append(Front, Ns, Vs).

%!  number_words(+Digits:atom, -Words:list(atom)) is det.
%   How a number in a label is said: 0-999 as a number ("twenty one", "one hundred five"), with a
%   leading zero or more than three digits digit by digit.
number_words(D, Ws) :-
    atom_codes(D, Cs),
    (   ( Cs = [0'0, _|_] ; length(Cs, L), L > 3 )
    ->  maplist([C, W]>>( N is C - 0'0, unit_word(N, W) ), Cs, Ws)
    ;   number_codes(N, Cs), below_thousand(N, Ws) ).

below_thousand(N, Ws) :- N < 100, !, below_hundred(N, Ws).
below_thousand(N, [U, hundred|Rest]) :-
    H is N // 100, unit_word(H, U), R is N mod 100, ( R =:= 0 -> Rest = [] ; below_hundred(R, Rest) ).
below_hundred(N, [W]) :- N < 20, !, unit_word(N, W).
below_hundred(N, Ws) :-
    T is N // 10, nth0(T, [_, _, twenty, thirty, forty, fifty, sixty, seventy, eighty, ninety], TW),
    U is N mod 10, ( U =:= 0 -> Ws = [TW] ; unit_word(U, UW), Ws = [TW, UW] ).
unit_word(N, W) :-
    nth0(N, [zero, one, two, three, four, five, six, seven, eight, nine, ten, eleven, twelve, thirteen,
             fourteen, fifteen, sixteen, seventeen, eighteen, nineteen], W).
split_digits(A, W, D) :-
    atom_codes(A, Cs), append(Wc, Dc, Cs), Wc \== [], Dc = [D0|_], code_type(D0, digit),
    forall(member(X, Dc), code_type(X, digit)), last(Wc, L), \+ code_type(L, digit), !,
    atom_codes(W, Wc), atom_codes(D, Dc).

retract_instance(KB, Label) :-
    retract(KB:inst(Label, C)), retractall(KB:cinst(C, Label)),
    retractall(KB:pose(Label, _, _, _)), retractall(KB:centroid(Label, _, _)),
    retractall(KB:prop(Label, _, _)), retractall(KB:generated(Label)),
    forall(retract(KB:occ(Label, Cell)), retractall(KB:cell_inst(Cell, Label))),
    retractall(KB:inst_area(Label, _)), retractall(KB:label_lex(_, _, Label)),
    retractall(KB:bucket(_, Label)), retractall(KB:cbucket(_, _, Label)), retractall(KB:inst_word(Label, _)).

%!  forget(+KB, +Label) is det.
forget(KB, Label) :-
    known_label(KB, Label),
    transaction(retract_instance(KB, Label)).

known_label(KB, Label) :-
    (   atom(Label), KB:inst(Label, _) -> true
    ;   format(string(M), "no instance labelled ~w is known", [Label]), kb_error(M, label) ).

%!  update_pose(+KB, +Label, +Spec) is det.
%   New position (x, y, theta) and cells; everything else is kept.
update_pose(KB, Label, Spec) :-
    known_label(KB, Label),
    instance_doc(KB, Label, Old),
    transaction(( retract_instance(KB, Label),
                  put_dict(Spec, Old, New0),
                  New = New0.put(_{label: Label}),
                  assert_instance(KB, Label, Old.concept, New) )).

%!  instance_doc(+KB, +Label, -Dict) is det.
%   The instance signature as a dict (what dump_world/2 saves and assert_instance/4 reads).
instance_doc(KB, Label, D) :-
    KB:inst(Label, C),
    KB:pose(Label, X, Y, T0),
    ( T0 == none -> T = null ; T = T0 ),
    KB:centroid(Label, GX, GY),
    findall(Cell, KB:occ(Label, Cell), Cells),
    findall(K-V, KB:prop(Label, K, V), KVs), dict_pairs(Props, _, KVs),
    ( KB:inst_area(Label, A) -> true ; A = null ),
    ( KB:generated(Label) -> G = true ; G = false ),
    findall(W, KB:inst_word(Label, W), Words),
    D = _{label: Label, concept: C, x: X, y: Y, theta: T, centroid: [GX, GY], cells: Cells,
          props: Props, area: A, generated: G, words: Words}.

dump_world(KB, D) :-
    findall(I, ( KB:inst(L, _), instance_doc(KB, L, I) ), Is),
    ( KB:robot(X, Y, T) -> R = [X, Y, T] ; R = null ),
    findall(B-N, KB:seq(B, N), Seq), dict_pairs(SeqD, _, Seq),
    D = _{instances: Is, robot: R, sequences: SeqD}.

restore_world(KB, D) :-
    transaction(( forall(KB:inst(L, _), retract_instance(KB, L)),
                  retractall(KB:robot(_, _, _)), retractall(KB:seq(_, _)),
                  forall(member(I0, D.instances),
                         ( atom_dict_values(I0, I), world_add_instance(KB, I, _) )),
                  (   D.robot = [X, Y, T] -> assertz(KB:robot(X, Y, T)) ; true ),
                  forall(get_dict(B, D.sequences, N), assertz(KB:seq(B, N))) )).

%   JSON strings to atoms where the instance needs atoms.
atom_dict_values(I0, I) :-
    atom_string(L, I0.label), atom_string(C, I0.concept),
    maplist([S, A]>>atom_string(A, S), I0.cells, Cells),
    ( I0.area == null -> A = null ; atom_string(A, I0.area) ),
    I = I0.put(_{label: L, concept: C, cells: Cells, area: A}).

% ---- memorize (thesis §3.3.3, §3.4.3) -------------------------------------------------------------

%!  memorize(+KB, +Spec, -Reply) is det.
%   Spec: label (or null), concept, x, y, theta, cells, props, on_conflict (ask | keep | replace),
%   replace (labels), colocated_distance. Reply: status added | duplicate | resolved | conflict,
%   label, message, existing (labels), warnings.
memorize(KB, Spec, Reply) :-
    C = Spec.concept,
    check_concept(KB, C, concept),
    (   top_class(KB, C, 'Area')
    ->  format(string(M), "~w is an area: areas come from the map's room tags", [C]), kb_error(M, concept)
    ;   true ),
    Label0 = Spec.label,
    colocated(KB, Spec, Here),
    (   Label0 \== null, KB:inst(Label0, C0)
    ->  concept_name(KB, C0, N0),
        (   \+ related(KB, C, C0, _)
        ->  format(string(M), "the label ~w is already used for a ~w", [Label0, N0]), kb_error(M, label)
        ;   memberchk(Label0, Here) -> true
        ;   format(string(M), "the label ~w is already used for a ~w somewhere else (update moves it)",
                   [Label0, N0]), kb_error(M, label) )
    ;   true ),
    transaction(memorize_(KB, Spec, C, Label0, Here, Reply0)),
    warnings(KB, C, Spec, Ws),
    Reply = Reply0.put(warnings, Ws).

memorize_(KB, Spec, C, Label0, Here, Reply) :-
    (   Label0 \== null, memberchk(Label0, Here)
    ->  concept_name(KB, C, N), article(N, Art),
        format(string(Msg), "I already know that ~w ~w is here.", [Art, N]),
        Reply = _{status: duplicate, label: Label0, message: Msg, existing: [Label0]}
    ;   member(L, Here), KB:inst(L, C0), related(KB, C, C0, How)
    ->  resolve(KB, L, C0, C, How, Reply)
    ;   Here \== [], Spec.on_conflict == "ask"
    ->  maplist([L, N]>>( KB:inst(L, CL), concept_name(KB, CL, N) ), Here, Names),
        names_phrase(Names, Ph),
        ( Here = [_] -> Verb = "is", Pron = "it" ; Verb = "are", Pron = "them" ),
        format(string(Msg), "I know that ~w ~w also here. Should I keep ~w in my memory?",
               [Ph, Verb, Pron]),
        Reply = _{status: conflict, label: null, message: Msg, existing: Here}
    ;   (   Spec.on_conflict == "replace"
        ->  ( get_dict(replace, Spec, R), R \== null, R \== [] -> maplist(to_atom, R, Rs) ; Rs = Here ),
            maplist([L, NL]>>( known_label(KB, L), KB:inst(L, CL), concept_name(KB, CL, NL) ), Rs, RNames),
            forall(member(L, Rs), retract_instance(KB, L))
        ;   Rs = [], RNames = [] ),
        new_label(KB, C, Label0, Label, Gen),
        assert_instance(KB, Label, C, Spec.put(_{label: Label, generated: Gen})),
        concept_name(KB, C, N), article(N, Art),
        (   Rs == []
        ->  format(string(Msg), "I have memorized ~w ~w.", [Art, N])
        ;   maplist([NL, T]>>format(string(T), "the ~w", [NL]), RNames, Ts),
            atomic_list_concat(Ts, ' and ', Removed),
            format(string(Msg), "Ok, I have removed ~w and I have memorized the ~w.", [Removed, N]) ),
        Reply = _{status: added, label: Label, message: Msg, existing: Rs} ).

to_atom(S, A) :- atom_string(A, S).

%   A co-located object whose concept is the same, a synonym (the same concept), or more
%   generic/specific: keep the more specific concept.
resolve(KB, L, C0, C, How, Reply) :-
    concept_name(KB, C0, N0), article(N0, A0),
    (   How == more_specific
    ->  concept_name(KB, C, N), article(N, A),
        (   KB:generated(L)          % a label made from the concept follows it: cabinet1 -> book_cabinet1
        ->  instance_doc(KB, L, Doc), retract_instance(KB, L),
            new_label(KB, C, null, L2, _),
            assert_instance(KB, L2, C, Doc.put(_{label: L2, generated: true}))
        ;   retract(KB:inst(L, C0)), retract(KB:cinst(C0, L)),
            assertz(KB:inst(L, C)), assertz(KB:cinst(C, L)), L2 = L,
            (   KB:bucket(Key, L)
            ->  retractall(KB:cbucket(_, _, L)), forall(KB:anc(C, Anc), assertz(KB:cbucket(Key, Anc, L)))
            ;   true ) ),
        format(string(Msg), "I already know that ~w ~w is here. Now I know that this is ~w ~w.",
               [A0, N0, A, N]),
        Reply = _{status: resolved, label: L2, message: Msg, existing: [L]}
    ;   format(string(Msg), "I already know that ~w ~w is here.", [A0, N0]),
        Reply = _{status: duplicate, label: L, message: Msg, existing: [L]} ).

%   Objects sharing a cell with the new one; without cells, within colocated_distance.
colocated(KB, Spec, Here) :-
    ( get_dict(cells, Spec, Cells), Cells \== [] -> true ; Cells = [] ),
    (   Cells \== []
    ->  findall(L, ( member(Cell0, Cells), to_atom(Cell0, Cell), KB:cell_inst(Cell, L), \+ area_instance(KB, L) ), L0)
    ;   D = Spec.colocated_distance, X = Spec.x, Y = Spec.y,
        bucket_size(B), K is ceiling(D / B), K0 is -K, BX0 is floor(X / B), BY0 is floor(Y / B),
        findall(L, ( between(K0, K, DX), between(K0, K, DY), BX is BX0 + DX, BY is BY0 + DY,
                     bucket_key_ij(BX, BY, Key), KB:bucket(Key, L), KB:pose(L, LX, LY, _), \+ area_instance(KB, L),
                     (LX - X)**2 + (LY - Y)**2 < D*D ), L0) ),
    sort(L0, Here).

area_instance(KB, L) :- KB:inst(L, C), top_class(KB, C, 'Area').
area_instance(KB, L) :- KB:inst(L, C), ( KB:anc(C, 'Person') ; KB:anc(C, 'Robot') ), !.

new_label(_, _, Label0, Label0, false) :- Label0 \== null, !.
new_label(KB, C, null, Label, true) :-
    concept_name(KB, C, N), text_tokens(N, Ts), atomic_list_concat(Ts, '_', Base),
    ( KB:seq(Base, K0) -> true ; K0 = 0 ),
    next_free(KB, Base, K0, K, Label),
    retractall(KB:seq(Base, _)), assertz(KB:seq(Base, K)).

next_free(KB, Base, K0, K, Label) :-
    K1 is K0 + 1, atom_concat(Base, K1, L1),
    (   KB:inst(L1, _) -> next_free(KB, Base, K1, K, Label) ; K = K1, Label = L1 ).

article(Name, Art) :-
    sub_string(Name, 0, 1, _, F), string_lower(F, L),
    ( sub_string("aeiou", _, 1, _, L) -> Art = "an" ; Art = "a" ).

names_phrase(Names, Ph) :-
    maplist([N, P]>>( article(N, A), format(string(P), "~w ~w", [A, N]) ), Names, Ps),
    (   append(Init, [Last], Ps), Init \== []
    ->  atomic_list_concat(Init, ', ', I), format(string(Ph), "~w and ~w", [I, Last])
    ;   Ps = [Ph] ).

%   A measured size outside the concept's typical range (or its nearest ancestor's) is flagged.
warnings(KB, C, Spec, Ws) :-
    (   get_dict(size, Spec, [W, H, D]), KB:anc(C, A), KB:size(A, RW, RH, RD)
    ->  concept_name(KB, C, N),
        findall(Msg, ( member(Dim-V-R, [width-W-RW, height-H-RH, depth-D-RD]),
                       number(V), R = [Lo, Hi], number(Lo), number(Hi), ( V < Lo ; V > Hi ),
                       format(string(Msg), "the measured ~w ~3f m is implausible for ~w (~w-~w m)",
                              [Dim, V, N, Lo, Hi]) ), Ws)
    ;   Ws = [] ).
