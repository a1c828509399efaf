/*  The knowledge base's one entry point from Python: handle(+RequestJSON, -ReplyJSON).

    knowbot.kb sends every request as a JSON text in a Prolog *string*; it is parsed here by
    library(http/json), so user words and labels arrive as strings and atoms, never as goals.
    Each knowledge base is a module kb_<N> holding its domain and world facts.
*/
:- module(knowbot_api, [handle/2]).
:- use_module(library(http/json)).
:- use_module(library(apply)).
:- use_module(library(lists)).
:- use_module(domain).
:- use_module(world_knowledge).
:- use_module(spatial).
:- use_module(profile).

:- dynamic kb_counter/1.
kb_counter(0).

handle(Text, Reply) :-
    catch(( atom_json_dict(Text, Req, [value_string_as(string), null(null), true(true), false(false)]),
            atom_string(Op, Req.op),
            (   dispatch(Op, Req, Result) -> true
            ;   format(string(M), "the knowledge base could not do ~w", [Op]), throw(error(knowbot(M, null), _)) ) ),
          E, error_reply(E, Err)),
    (   var(Err) -> Out = _{result: Result} ; Out = _{error: Err} ),
    with_output_to(string(Reply),
                   json_write_dict(current_output, Out, [width(0), null(null), true(true), false(false)])).

error_reply(error(knowbot(Message, Field), _), _{message: Message, field: Field}) :- !.
error_reply(E, _{message: M, field: null}) :-
    catch(message_to_codes(E, M), _, format(string(M), "~q", [E])).
message_to_codes(E, M) :-
    message_to_codes(E, [], Codes) -> string_codes(M, Codes) ; format(string(M), "~q", [E]).
message_to_codes(E, _, Codes) :-
    '$messages':translate_message(E, Lines, []),
    with_output_to(codes(Codes), print_message_lines(current_output, '', Lines)).

kb(Req, KB) :-
    atom_string(KB, Req.kb),
    (   current_module(KB), sub_atom(KB, 0, _, _, kb_) -> true
    ;   format(string(M), "no knowledge base ~w", [KB]), throw(error(knowbot(M, kb), _)) ).

atoms(Ss, As) :- maplist([S, A]>>( string(S) -> atom_string(A, S) ; A = S ), Ss, As).
atom_or_null(null, null) :- !.
atom_or_null(S, A) :- atom_string(A, S).

%   A spec from JSON: labels, concepts and cells as atoms.
spec(S0, S) :-
    ( get_dict(label, S0, L0) -> atom_or_null(L0, L) ; L = null ),
    ( get_dict(concept, S0, C0) -> atom_or_null(C0, C) ; C = null ),
    ( get_dict(cells, S0, Cs0) -> atoms(Cs0, Cs) ; Cs = [] ),
    ( get_dict(area, S0, A0) -> atom_or_null(A0, A) ; A = null ),
    ( get_dict(props, S0, P) -> true ; P = _{} ),
    S = S0.put(_{label: L, concept: C, cells: Cs, area: A, props: P}).

dispatch(echo, Req, Req.x).
dispatch(new_kb, _, KB) :-
    retract(kb_counter(N0)), N is N0 + 1, assertz(kb_counter(N)),
    atom_concat(kb_, N, KB),
    domain_declare(KB), world_declare(KB), profile_declare(KB).
dispatch(drop_kb, Req, true) :-
    kb(Req, KB),
    forall(( current_predicate(KB:P/A), functor(H, P, A), predicate_property(KB:H, dynamic) ),
           retractall(KB:H)).
dispatch(load_domain_file, Req, true) :-
    kb(Req, KB), atom_string(F, Req.file), domain_load_file(KB, F).
dispatch(add_domain, Req, true) :-
    kb(Req, KB), atom_string(Src, Req.source),
    maplist(json_fact(Src), Req.facts, Facts),
    domain_add_facts(KB, Facts, Src).
dispatch(finish_domain, Req, N) :-
    kb(Req, KB), domain_finish(KB), aggregate_all(count, KB:concept(_), N).
dispatch(load_map, Req, N) :-
    kb(Req, KB), atom_string(Src, Req.source),
    transaction(world_load_map(KB, Req.text, Src)),
    aggregate_all(count, KB:map_cell(_, _, _, _, _), N).
dispatch(add_instances, Req, Labels) :-
    kb(Req, KB),
    transaction(maplist([S0, L]>>( spec(S0, S), world_add_instance(KB, S, L) ), Req.specs, Labels)).
dispatch(memorize, Req, Reply) :-
    kb(Req, KB), spec(Req.spec, S), memorize(KB, S, Reply).
dispatch(forget, Req, true) :-
    kb(Req, KB), atom_string(L, Req.label), forget(KB, L).
dispatch(update, Req, Doc) :-
    kb(Req, KB), atom_string(L, Req.label), spec(Req.spec, S0),
    dict_pairs(S0, T, Ps0), exclude([K-_]>>memberchk(K, [label, concept, area, props]), Ps0, Ps),
    dict_pairs(S, T, Ps),
    update_pose(KB, L, S), instance_doc(KB, L, Doc).
dispatch(instance, Req, Doc) :-
    kb(Req, KB), atom_string(L, Req.label),
    (   instance_doc(KB, L, Doc) -> true
    ;   format(string(M), "no instance labelled ~w is known", [L]), throw(error(knowbot(M, label), _)) ).
%   The names the user can call an instance by: its label's words ("lab1", "lab 1", "lab one") and
%   the words it was memorised with.
dispatch(label_names, Req, Ws) :-
    kb(Req, KB), atom_string(L, Req.label),
    (   KB:inst(L, _) -> true
    ;   format(string(M), "no instance labelled ~w is known", [L]), throw(error(knowbot(M, label), _)) ),
    findall(W, ( KB:label_lex(F, R, L), atomic_list_concat([F|R], ' ', W) ), Ws0), sort(Ws0, Ws).
dispatch(instances, Req, Docs) :-
    kb(Req, KB),
    (   Req.concept == null -> findall(L, KB:inst(L, _), Ls)
    ;   atom_string(C, Req.concept), concept_instances(KB, C, Ls) ),
    maplist(instance_doc(KB), Ls, Docs).
dispatch(dump, Req, D) :- kb(Req, KB), dump_world(KB, D).
dispatch(clear_instances, Req, true) :-
    kb(Req, KB), dump_world(KB, D), restore_world(KB, D.put(instances, [])).
dispatch(restore, Req, true) :- kb(Req, KB), restore_world(KB, Req.world).
dispatch(set_robot, Req, true) :-
    kb(Req, KB), Req.pose = [X, Y, T],
    transaction(( retractall(KB:robot(_, _, _)), assertz(KB:robot(X, Y, T)) )).
dispatch(lookup, Req, Cs) :-
    kb(Req, KB), text_tokens(Req.text, Ts),
    (   lex_match(KB, Ts, Cs, []) -> true ; Cs = [] ).
dispatch(concept, Req, Info) :-
    kb(Req, KB), atom_string(C, Req.concept),
    (   KB:concept(C) -> true
    ;   format(string(M), "unknown concept ~w", [C]), throw(error(knowbot(M, concept), _)) ),
    ( KB:parent(C, P) -> true ; P = null ),
    findall(A, ( KB:anc(C, A), A \== C ), As),
    findall(D, ( KB:desc(C, D), D \== C ), Ds),
    findall(W, ( KB:word_of(C, Ws), atomic_list_concat(Ws, ' ', W) ), Words),
    ( top_class(KB, C, Top) -> true ; Top = null ),
    ( KB:abstract(C) -> Abs = true ; Abs = false ),
    findall(A2, KB:usually_in(C, A2), Us),
    (   KB:size(C, W0, H0, D0) -> maplist(range_json, [W0, H0, D0], Size) ; Size = null ),
    concept_name(KB, C, Name),
    Info = _{concept: C, name: Name, parent: P, ancestors: As, descendants: Ds, words: Words,
             top: Top, abstract: Abs, usually_in: Us, size: Size}.
dispatch(concepts, Req, Cs) :- kb(Req, KB), findall(C, KB:concept(C), Cs).
dispatch(parse, Req, Doc) :-
    kb(Req, KB), atoms(Req.tokens, Ts),
    (   parse_description(KB, Ts, NP, S-E) -> np_json(NP, J), Doc = _{np: J, span: [S, E]}
    ;   Doc = null ).
dispatch(ground, Req, Res) :-
    kb(Req, KB), atoms(Req.tokens, Ts),
    (   parse_description(KB, Ts, NP, S-E)
    ->  ground(KB, NP, Req.opts, R0), np_json(NP, J),
        Res = R0.put(_{span: [S, E], np: J})
    ;   Res = null ).
dispatch(relations, _, Rs) :- relation_names(Rs).
%   Everything the language layer's lexicon needs: each name of a concept with the concept's top class
%   (and whether it is a person), each label's words, and the relation phrases.
dispatch(lexicon, Req, _{names: Ns, labels: Ls, relations: Rs}) :-
    kb(Req, KB),
    findall([W, C, T, P], ( KB:word_of(C, Ws), atomic_list_concat(Ws, ' ', W),
                            ( top_class(KB, C, T) -> true ; T = null ),
                            ( KB:anc(C, 'Person') -> P = true ; P = false ) ), Ns),
    findall([W, L, C], ( KB:label_lex(F, R, L), atomic_list_concat([F|R], ' ', W), KB:inst(L, C) ), Ls),
    findall([W, R], ( kb_spatial:rel_phrase(Ws, R), atomic_list_concat(Ws, ' ', W) ), Rs).
dispatch(relation_start, Req, B) :-
    atoms(Req.tokens, Ts), ( starts_relation(Ts) -> B = true ; B = false ).
dispatch(stats, Req, _{instances: NI, cells: NC, concepts: NK}) :-
    kb(Req, KB), aggregate_all(count, KB:inst(_, _), NI),
    aggregate_all(count, KB:map_cell(_, _, _, _, _), NC), aggregate_all(count, KB:concept(_), NK).

%   The user profiles (profile.pl): sensing descriptors, sd_grounding counts, preference models.
dispatch(Op, Req, Result) :-
    profile_op(Op), kb(Req, KB), profile_dispatch(Op, KB, Req, Result).

range_json(R, null) :- var(R), !.
range_json([A, B], [A1, B1]) :- ( var(A) -> A1 = null ; A1 = A ), ( var(B) -> B1 = null ; B1 = B ).

np_json(robot, "robot") :- !.
np_json(np(Q, Mods, Head, Rel), _{quant: Q, modifiers: Mods, head: H, relation: R}) :-
    (   Head = labels(Ls) -> H = _{labels: Ls}
    ;   Head = concepts(Cs) -> H = _{concepts: Cs}
    ;   H = "one" ),
    (   Rel == none -> R = null
    ;   Rel = rel(Name, Ref), np_json(Ref, RJ), R = _{name: Name, reference: RJ} ).

%   A domain fact from YAML (through JSON): {concept, parent, words, abstract, size, usually_in}.
json_fact(Src, J, fact(T, Src)) :-
    (   get_dict(concept, J, C0), get_dict(parent, J, P0)
    ->  atom_string(C, C0), atom_string(P, P0),
        ( get_dict(words, J, Ws) -> true ; Ws = [] ),
        T = c(C, P, Ws)
    ;   get_dict(abstract, J, C0) -> atom_string(C, C0), T = abstract(C)
    ;   get_dict(usually_in, J, [C0, A0]) -> atom_string(C, C0), atom_string(A, A0), T = usually_in(C, A)
    ;   get_dict(size, J, [C0, W, H, D]) -> atom_string(C, C0), maplist(json_range, [W, H, D], [RW, RH, RD]),
        T = size(C, RW, RH, RD)
    ;   format(string(M), "~w: not a domain entry: ~w", [Src, J]), throw(error(knowbot(M, file), _)) ).
json_range(null, _) :- !.
json_range([A, B], [A1, B1]) :- ( A == null -> true ; A1 = A ), ( B == null -> true ; B1 = B ).
