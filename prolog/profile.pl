/*  User knowledge (thesis chapter 5): what the robot can sense, the words each user has used for
    things it cannot sense, and each user's spatial preference models. Held per knowledge base in its
    module KB, next to the domain and world knowledge; every update runs inside transaction/1, so a
    failed or refused update leaves the knowledge base exactly as before.

    Facts in KB:
      sd_descriptor(Name)                   a sensing descriptor the robot has (colour, shape, ...; §5.1.1)
      sd_word(Word, Descriptor, Value)      a word that is an instance of Descriptor, Value its canonical
                                            form ("large" -> size big); the descriptor's known values
      sd_sensed(Entity, Descriptor, Value)  what sensing gave for an instance (f_sensing: D -> SD)
      sd_grounding(User, Word, Entity, N)   sd_grounding(Word, Entity) of the thesis, with its count N > 0:
                                            the User used Word, which the robot cannot sense, for Entity
      cdsr_model(User, Task, Param, Doc)    a Context-Dependent Spatial Region model (§5.2.1): Doc is a
                                            dict (relation, target, room, sigma, prior)
      cdsr_feedback(User, Task, Param, Seq, X, Y, Good)   the Boolean feedback of that model, in order

    Words, users, tasks and labels arrive from knowbot_api as atoms taken from JSON strings: they are
    data, never goals.
*/
:- module(kb_profile, [profile_declare/1, profile_op/1, profile_dispatch/4]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(domain).

:- discontiguous profile_dispatch/4.

%!  profile_declare(+KB) is det.
%   The dynamic predicates of a knowledge base's user knowledge.
profile_declare(KB) :-
    forall(member(P, [sd_descriptor/1, sd_word/3, sd_sensed/3, sd_grounding/4, cdsr_model/4,
                      cdsr_feedback/7, cdsr_seq/1]),
           dynamic(KB:P)).

%!  profile_op(?Op) is nondet.
%   The requests this module answers (knowbot_api dispatches them here).
profile_op(sd_declare).
profile_op(sd_descriptors).
profile_op(sd_sense).
profile_op(sd_sensed).
profile_op(sd_classify).
profile_op(sd_filter).
profile_op(sd_analyse).
profile_op(sd_counts).
profile_op(sd_add).
profile_op(sd_forget).
profile_op(cdsr_create).
profile_op(cdsr_get).
profile_op(cdsr_models).
profile_op(cdsr_feedback).
profile_op(cdsr_forget).
profile_op(profile_dump).
profile_op(profile_restore).

to_atom(S, A) :- ( atom(S) -> A = S ; string(S) -> atom_string(A, S) ; A = S ).
to_atoms(Ss, As) :- maplist(to_atom, Ss, As).

text_arg(Req, Key, A) :-
    (   get_dict(Key, Req, S), ( string(S) ; atom(S) ), S \== '', S \== ""
    ->  to_atom(S, A)
    ;   format(string(M), "~w must be a non-empty text", [Key]), kb_error(M, Key) ).

known_entity(KB, E) :-
    (   KB:inst(E, _) -> true
    ;   format(string(M), "no instance labelled ~w is known", [E]), kb_error(M, entity) ).

%!  profile_dispatch(+Op, +KB, +Req, -Result) is det.

% ---- sensing descriptors (§5.1.1) -------------------------------------------------------------------

%   Replaces the robot's descriptors: [{name, words: [[Word, Value], ...]}]. What was sensed with a
%   descriptor that is no longer declared is forgotten; the users' groundings stay.
profile_dispatch(sd_declare, KB, Req, N) :-
    Ds = Req.descriptors,
    must_be(list, Ds),
    transaction(( retractall(KB:sd_descriptor(_)), retractall(KB:sd_word(_, _, _)),
                  forall(member(D, Ds), declare_descriptor(KB, D)),
                  forall(( KB:sd_sensed(E, Name, V), \+ KB:sd_descriptor(Name) ),
                         retract(KB:sd_sensed(E, Name, V))) )),
    aggregate_all(count, KB:sd_descriptor(_), N).
profile_dispatch(sd_descriptors, KB, _, Docs) :-
    findall(_{name: D, values: Vs, words: Ws, pairs: Ps},
            ( KB:sd_descriptor(D),
              findall(V, KB:sd_word(_, D, V), Vs0), list_to_set(Vs0, Vs),
              findall(W, KB:sd_word(W, D, _), Ws),
              findall([W, V], KB:sd_word(W, D, V), Ps) ), Docs).
%   What sensing gave: facts [[Entity, Descriptor, Value], ...] replace those of the same entities
%   (all of them with replace: true).
profile_dispatch(sd_sense, KB, Req, N) :-
    must_be(list, Req.facts),
    maplist([F, s(E, D, V)]>>( F = [E0, D0, V0], to_atom(E0, E), to_atom(D0, D), to_atom(V0, V) ),
            Req.facts, Fs),
    transaction(( (   get_dict(replace, Req, true) -> retractall(KB:sd_sensed(_, _, _))
                  ;   forall(member(s(E, _, _), Fs), retractall(KB:sd_sensed(E, _, _))) ),
                  forall(member(s(E, D, V), Fs),
                         ( known_entity(KB, E),
                           (   KB:sd_descriptor(D) -> true
                           ;   format(string(M), "~w is not a sensing descriptor of this robot", [D]),
                               kb_error(M, descriptor) ),
                           assertz(KB:sd_sensed(E, D, V)) )) )),
    aggregate_all(count, KB:sd_sensed(_, _, _), N).
profile_dispatch(sd_sensed, KB, Req, Docs) :-
    (   get_dict(entity, Req, E0), E0 \== null -> to_atom(E0, E) ; true ),
    findall([E, D, V], KB:sd_sensed(E, D, V), Docs).
%   selectUnknownInstances of Algorithm 3: each word with its descriptor and value, or null.
profile_dispatch(sd_classify, KB, Req, Docs) :-
    to_atoms(Req.words, Ws),
    maplist([W, Doc]>>(   KB:sd_word(W, D, V) -> Doc = _{word: W, descriptor: D, value: V}
                      ;   Doc = _{word: W, descriptor: null, value: null} ), Ws, Docs).
%   The entities that have, for every known word, the value it names.
profile_dispatch(sd_filter, KB, Req, Es) :-
    to_atoms(Req.entities, Es0), to_atoms(Req.words, Ws),
    include([E]>>forall(member(W, Ws), ( KB:sd_word(W, D, V), KB:sd_sensed(E, D, V) )), Es0, Es).
%   One step of Algorithm 3 in one request: the words classified, the entities that have the known
%   words' values (of these words, and of these words with the earlier ones, said), and the user's counts.
profile_dispatch(sd_analyse, KB, Req, _{classified: Cl, now: Now, all: All, counts: Rows}) :-
    profile_dispatch(sd_classify, KB, Req, Cl),
    to_atoms(Req.words, Ws), to_atoms(Req.said, Said), to_atoms(Req.entities, Es0),
    include([W]>>(KB:sd_word(W, _, _)), Ws, KWs),
    append(Said, KWs, AllWs0), list_to_set(AllWs0, AllWs), include([W]>>(KB:sd_word(W, _, _)), AllWs, KAll),
    include([E]>>forall(member(W, KWs), ( KB:sd_word(W, D, V), KB:sd_sensed(E, D, V) )), Es0, Now),
    include([E]>>forall(member(W, KAll), ( KB:sd_word(W, D, V), KB:sd_sensed(E, D, V) )), Es0, All),
    (   Req.user == null -> Rows = []
    ;   text_arg(Req, user, U), findall([W, E, N], KB:sd_grounding(U, W, E, N), Rows) ).
profile_dispatch(sd_counts, KB, Req, Rows) :-
    text_arg(Req, user, U),
    findall([W, E, N], KB:sd_grounding(U, W, E, N), Rows).
%   Adds By (may be negative) to the count of each word for Entity; a count that reaches 0 is removed.
%   Returns the new counts of the words.
profile_dispatch(sd_add, KB, Req, Rows) :-
    text_arg(Req, user, U), text_arg(Req, entity, E), to_atoms(Req.words, Ws),
    By = Req.by, must_be(integer, By),
    known_entity(KB, E),
    transaction(forall(member(W, Ws), add_count(KB, U, W, E, By))),
    findall([W, E, N], ( member(W, Ws), KB:sd_grounding(U, W, E, N) ), Rows).
profile_dispatch(sd_forget, KB, Req, N) :-
    text_arg(Req, user, U),
    aggregate_all(count, KB:sd_grounding(U, _, _, _), N),
    transaction(retractall(KB:sd_grounding(U, _, _, _))).

declare_descriptor(KB, D) :-
    (   is_dict(D), get_dict(name, D, N0), get_dict(words, D, Ws), is_list(Ws) -> true
    ;   kb_error("a descriptor is {name, words: [[word, value], ...]}", descriptors) ),
    to_atom(N0, N),
    assertz(KB:sd_descriptor(N)),
    forall(member(P, Ws),
           (   P = [W0, V0] -> to_atom(W0, W), to_atom(V0, V),
               (   KB:sd_word(W, D2, _), D2 \== N
               ->  format(string(M), "the word ~w is already an instance of ~w", [W, D2]), kb_error(M, descriptors)
               ;   KB:sd_word(W, N, _) -> true
               ;   assertz(KB:sd_word(W, N, V)) )
           ;   kb_error("a descriptor word is [word, value]", descriptors) )).

add_count(KB, U, W, E, By) :-
    (   retract(KB:sd_grounding(U, W, E, N0)) -> true ; N0 = 0 ),
    N is N0 + By,
    (   N > 0 -> assertz(KB:sd_grounding(U, W, E, N)) ; true ).

% ---- preference models (§5.2.1) ---------------------------------------------------------------------

model_key(Req, U, T, P) :-
    text_arg(Req, user, U), text_arg(Req, task, T), text_arg(Req, param, P).

known_model(KB, U, T, P) :-
    (   KB:cdsr_model(U, T, P, _) -> true
    ;   findall(S, ( KB:cdsr_model(U1, T1, P1, _), format(string(S), "~w/~w/~w", [U1, T1, P1]) ), Ss),
        (   Ss == [] -> Known = "none" ; atomic_list_concat(Ss, ', ', Known) ),
        format(string(M), "no preference model for user ~w, task ~w, parameter ~w (models: ~w)",
               [U, T, P, Known]),
        kb_error(M, model) ).

profile_dispatch(cdsr_create, KB, Req, true) :-
    model_key(Req, U, T, P),
    Doc = Req.doc, must_be(dict, Doc),
    (   KB:cdsr_model(U, T, P, _), \+ get_dict(replace, Req, true)
    ->  format(string(M), "a preference model for user ~w, task ~w, parameter ~w already exists", [U, T, P]),
        kb_error(M, model)
    ;   true ),
    transaction(( retractall(KB:cdsr_model(U, T, P, _)), retractall(KB:cdsr_feedback(U, T, P, _, _, _, _)),
                  assertz(KB:cdsr_model(U, T, P, Doc)) )).
profile_dispatch(cdsr_get, KB, Req, _{user: U, task: T, param: P, doc: Doc, feedback: Fs}) :-
    model_key(Req, U, T, P), known_model(KB, U, T, P),
    KB:cdsr_model(U, T, P, Doc),
    feedback_rows(KB, U, T, P, Fs).
profile_dispatch(cdsr_models, KB, _, Docs) :-
    findall(_{user: U, task: T, param: P, doc: Doc, good: NG, bad: NB},
            ( KB:cdsr_model(U, T, P, Doc),
              aggregate_all(count, KB:cdsr_feedback(U, T, P, _, _, _, true), NG),
              aggregate_all(count, KB:cdsr_feedback(U, T, P, _, _, _, false), NB) ), Docs).
%   One Boolean feedback on the pose (X, Y) reached for the model; returns the counts.
profile_dispatch(cdsr_feedback, KB, Req, _{good: NG, bad: NB}) :-
    model_key(Req, U, T, P), known_model(KB, U, T, P),
    X = Req.x, Y = Req.y, G = Req.good,
    must_be(number, X), must_be(number, Y), must_be(boolean, G),
    transaction(( ( retract(KB:cdsr_seq(S0)) -> true ; S0 = 0 ), S is S0 + 1, assertz(KB:cdsr_seq(S)),
                  assertz(KB:cdsr_feedback(U, T, P, S, X, Y, G)) )),
    aggregate_all(count, KB:cdsr_feedback(U, T, P, _, _, _, true), NG),
    aggregate_all(count, KB:cdsr_feedback(U, T, P, _, _, _, false), NB).
profile_dispatch(cdsr_forget, KB, Req, true) :-
    model_key(Req, U, T, P), known_model(KB, U, T, P),
    transaction(( retractall(KB:cdsr_model(U, T, P, _)), retractall(KB:cdsr_feedback(U, T, P, _, _, _, _)) )).

feedback_rows(KB, U, T, P, Fs) :-
    findall(S-[X, Y, G], KB:cdsr_feedback(U, T, P, S, X, Y, G), Ps0),
    keysort(Ps0, Ps), pairs_values(Ps, Fs).

% ---- save and load -----------------------------------------------------------------------------------

profile_dispatch(profile_dump, KB, _, _{descriptors: Ds, sensed: Ss, groundings: Gs, models: Ms}) :-
    findall(_{name: N, words: WVs}, ( KB:sd_descriptor(N), findall([W, V], KB:sd_word(W, N, V), WVs) ), Ds),
    findall([E, D, V], KB:sd_sensed(E, D, V), Ss),
    findall([U, W, E, N], KB:sd_grounding(U, W, E, N), Gs),
    findall(_{user: U, task: T, param: P, doc: Doc, feedback: Fs},
            ( KB:cdsr_model(U, T, P, Doc), feedback_rows(KB, U, T, P, Fs) ), Ms).
profile_dispatch(profile_restore, KB, Req, true) :-
    Pr = Req.profile, must_be(dict, Pr),
    transaction(( forall(member(F, [sd_descriptor/1, sd_word/3, sd_sensed/3, sd_grounding/4, cdsr_model/4,
                                    cdsr_feedback/7, cdsr_seq/1]),
                         ( F = Name/Ar, functor(H, Name, Ar), retractall(KB:H) )),
                  get_dict(descriptors, Pr, Ds), get_dict(sensed, Pr, Ss), get_dict(groundings, Pr, Gs),
                  get_dict(models, Pr, Ms),
                  forall(member(D, Ds), declare_descriptor(KB, D)),
                  forall(member([E0, D0, V0], Ss),
                         ( maplist(to_atom, [E0, D0, V0], [E, D, V]), assertz(KB:sd_sensed(E, D, V)) )),
                  forall(member([U0, W0, E0, N], Gs),
                         ( maplist(to_atom, [U0, W0, E0], [U, W, E]), integer(N), N > 0,
                           assertz(KB:sd_grounding(U, W, E, N)) )),
                  restore_models(KB, Ms) )).

restore_models(KB, Ms) :-
    foldl(restore_model(KB), Ms, 0, N),
    assertz(KB:cdsr_seq(N)).

restore_model(KB, M, S0, S) :-
    get_dict(user, M, U0), get_dict(task, M, T0), get_dict(param, M, P0),
    get_dict(doc, M, Doc), get_dict(feedback, M, Fs),
    maplist(to_atom, [U0, T0, P0], [U, T, P]),
    assertz(KB:cdsr_model(U, T, P, Doc)),
    foldl(restore_feedback(KB, U, T, P), Fs, S0, S).

restore_feedback(KB, U, T, P, [X, Y, G], K0, K) :-
    K is K0 + 1, assertz(KB:cdsr_feedback(U, T, P, K, X, Y, G)).
