/*  Domain knowledge (thesis §3.2.1): the taxonomy under Area, StructuralElement and Object, synonyms,
    typical sizes and default locations, held per knowledge base in its own module KB.

    Domain files are read as data with read_term/3 and only the forms documented in
    domain/default.pl are accepted: nothing in a domain file is ever called.
*/
:- module(kb_domain,
          [ domain_declare/1,          % +KB
            domain_load_file/2,        % +KB, +File
            domain_add_facts/3,        % +KB, +Facts, +Source
            domain_finish/1,           % +KB
            concept_words/3,           % +KB, ?Concept, -Words
            concept_name/3,            % +KB, +Concept, -Name (string, "book cabinet")
            is_a/3,                    % +KB, ?Concept, ?Ancestor   (reflexive, transitive)
            top_class/3,               % +KB, +Concept, -Top
            related/4,                 % +KB, +C1, +C2, -How (same | more_specific | more_generic)
            concept_instances/3,       % +KB, +Concept, -Labels (Concept and every descendant)
            generic_fallback/3,        % +KB, +Concept, -Ancestor (nearest non-abstract ancestor)
            lex_match/4,               % +KB, +Tokens, -Concepts, -Rest (longest name first)
            kb_error/2,                % +Message, +Field
            text_tokens/2              % +Text, -Tokens
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).

kb_error(Message, Field) :- throw(error(knowbot(Message, Field), _)).

%!  domain_declare(+KB) is det.
%   The dynamic predicates of a knowledge base's domain part.
domain_declare(KB) :-
    forall(member(P, [concept/1, parent/2, abstract/1, size/4, usually_in/2, lex/3, lexv/3,
                      anc/2, desc/2, word_of/2, domain_source/2]),
           ( dynamic(KB:P) )).

%!  domain_load_file(+KB, +File) is det.
%   Reads a domain file as data; a syntax error or a form that is not allowed names file and line.
domain_load_file(KB, File) :-
    (   exists_file(File) -> true
    ;   format(string(M), "domain file ~w does not exist", [File]), kb_error(M, file) ),
    setup_call_cleanup(
        open(File, read, S, [encoding(utf8)]),
        read_facts(S, File, Facts),
        close(S)),
    domain_add_facts(KB, Facts, File).

read_facts(S, File, Facts) :-
    catch(read_term(S, T, [syntax_errors(error), term_position(Pos)]), E,
          syntax_error(E, File)),
    (   T == end_of_file -> Facts = []
    ;   stream_position_data(line_count, Pos, Line),
        Facts = [fact(T, File:Line)|More],
        read_facts(S, File, More) ).

syntax_error(error(syntax_error(What), Ctx), File) :- !,
    (   Ctx = stream(_, Line, _, _) -> true
    ;   Ctx = file(_, Line, _, _) -> true
    ;   Line = '?' ),
    format(string(M), "~w:~w: syntax error: ~w", [File, Line, What]),
    kb_error(M, file).
syntax_error(E, _) :- throw(E).

%!  domain_add_facts(+KB, +Facts, +Source) is det.
%   Facts is a list of fact(Term, Where). Every fact is checked before any is added.
domain_add_facts(KB, Facts, _Source) :-
    maplist(check_form, Facts),
    forall(member(fact(T, W), Facts), add_fact(KB, T, W)).

check_form(fact(T, W)) :-
    (   allowed(T) -> true
    ;   format(string(M), "~w: not a domain fact: ~q (allowed: c/3, abstract/1, size/4, usually_in/2)", [W, T]),
        kb_error(M, file) ).

allowed(c(C, P, Ws)) :- atom(C), atom(P), is_list(Ws), maplist(word_text, Ws).
allowed(abstract(C)) :- atom(C).
allowed(size(C, W, H, D)) :- atom(C), maplist(range, [W, H, D]).
allowed(usually_in(C, A)) :- atom(C), atom(A).
allowed((:- encoding(_))).

word_text(W) :- string(W), !.
word_text(W) :- atom(W).
range(R) :- var(R), !.
range([A, B]) :- maybe_number(A), maybe_number(B).
maybe_number(X) :- var(X), !.
maybe_number(X) :- number(X).

add_fact(_, (:- encoding(_)), _) :- !.
add_fact(KB, c(C, P, Ws), W) :- !,
    (   KB:concept(C), KB:parent(C, P0), P0 \== P
    ->  format(string(M), "~w: concept ~w is already a kind of ~w, not ~w", [W, C, P0, P]),
        kb_error(M, file)
    ;   true ),
    ( KB:concept(C) -> true ; assertz(KB:concept(C)) ),
    ( P == top -> true ; KB:parent(C, P) -> true ; assertz(KB:parent(C, P)) ),
    assertz(KB:domain_source(C, W)),
    concept_default_words(C, W0),
    append(W0, Ws, All),
    forall(member(Text, All), add_word(KB, Text, C)).
add_fact(KB, abstract(C), _) :- !, ( KB:abstract(C) -> true ; assertz(KB:abstract(C)) ).
add_fact(KB, size(C, W, H, D), _) :- !, retractall(KB:size(C, _, _, _)), assertz(KB:size(C, W, H, D)).
add_fact(KB, usually_in(C, A), _) :- !, ( KB:usually_in(C, A) -> true ; assertz(KB:usually_in(C, A)) ).

add_word(KB, Text, C) :-
    text_tokens(Text, [F|R]), !,
    (   KB:lex(F, R, C) -> true ; assertz(KB:lex(F, R, C)) ).
add_word(_, _, _).

%   "BookCabinet" -> "book cabinet", "T-shirt" -> "t-shirt"
concept_default_words(C, [Name]) :- split_camel(C, Name).

split_camel(C, Name) :-
    atom_codes(C, Cs),
    camel(Cs, Parts),
    atomic_list_concat(Parts, ' ', A),
    downcase_atom(A, D),
    atom_string(D, Name).
camel([], []).
camel([C|Cs], [W|Ws]) :-
    word_codes(Cs, Rest, Tail), atom_codes(W, [C|Rest]), camel(Tail, Ws).
word_codes([C|Cs], [C|R], T) :- \+ code_type(C, upper), !, word_codes(Cs, R, T).
word_codes(T, [], T).

%   Lower-case word atoms; punctuation other than - and ' separates words.
text_tokens(Text, Tokens) :-
    (   string(Text) -> S = Text ; atom_string(Text, S) ),
    string_lower(S, L),
    split_string(L, " \t\n,.;:!?()[]{}\"/_", " \t\n,.;:!?()[]{}\"/_", Parts),
    exclude(==(""), Parts, Ps),
    maplist([P, A]>>atom_string(A, P), Ps, Tokens).

%!  domain_finish(+KB) is det.
%   Checks the taxonomy (every parent a concept, no cycle, one of the three top classes above each
%   concept, default locations on known concepts) and materialises is-a.
domain_finish(KB) :-
    forall(KB:parent(C, P),
           (   KB:concept(P) -> true
           ;   KB:domain_source(C, W),
               format(string(M), "~w: ~w is a kind of ~w, which is not a concept", [W, C, P]),
               kb_error(M, file) )),
    retractall(KB:anc(_, _)), retractall(KB:desc(_, _)),
    forall(KB:concept(C),
           (   ancestors(KB, C, [C], As),
               forall(member(A, [C|As]), assertz(KB:anc(C, A))) )),
    forall(KB:concept(C),
           (   top_class(KB, C, _) -> true
           ;   format(string(M), "concept ~w is not under Area, StructuralElement or Object", [C]),
               kb_error(M, file) )),
    forall(KB:anc(C, A), assertz(KB:desc(A, C))),
    forall(KB:usually_in(C, A),
           (   KB:concept(C), KB:concept(A), KB:anc(A, 'Area') -> true
           ;   format(string(M), "usually_in(~w, ~w): both must be concepts, the second an Area", [C, A]),
               kb_error(M, file) )),
    index_lexicon(KB),
    retractall(KB:word_of(_, _)),
    forall(KB:lex(F, R, C), ( KB:word_of(C, [F|R]) -> true ; assertz(KB:word_of(C, [F|R])) )).

ancestors(KB, C, Seen, As) :-
    (   KB:parent(C, P)
    ->  (   memberchk(P, Seen)
        ->  format(string(M), "the taxonomy has a cycle through ~w", [P]), kb_error(M, file)
        ;   ancestors(KB, P, [P|Seen], As0), As = [P|As0] )
    ;   As = [] ).

is_a(KB, C, A) :- KB:anc(C, A).

top_class(KB, C, Top) :- member(Top, ['Area', 'StructuralElement', 'Object']), KB:anc(C, Top), !.

concept_words(KB, C, Words) :- findall(W, KB:word_of(C, W), Words).

concept_name(KB, C, Name) :-
    (   split_camel(C, Name0), text_tokens(Name0, Ts), KB:word_of(C, Ts) -> Name = Name0
    ;   KB:word_of(C, Ws) -> atomic_list_concat(Ws, ' ', A), atom_string(A, Name)
    ;   atom_string(C, Name) ).

related(_, C, C, same) :- !.
related(KB, C1, C2, more_specific) :- KB:anc(C1, C2), !.
related(KB, C1, C2, more_generic) :- KB:anc(C2, C1), !.

concept_instances(KB, C, Labels) :-
    findall(L, ( KB:desc(C, D), KB:cinst(D, L) ), Labels).

generic_fallback(KB, C, A) :-
    KB:parent(C, P),
    (   \+ KB:abstract(P) -> A = P ; generic_fallback(KB, P, A) ).

%!  lex_match(+KB, +Tokens, -Concepts, -Rest) is nondet.
%   A concept name at the start of Tokens, longest first; plurals ("sockets", "boxes") match too.
lex_match(KB, [T|Ts], Concepts, Rest) :-
    findall(N-(C-R), ( KB:lexv(T, Ws, C), append(Ws, R, Ts), length(Ws, N) ), L0),
    L0 \== [],
    pairs_keys(L0, Ns), sort(0, @>=, Ns, Lens),
    member(N, Lens),
    findall(C, member(N-(C-_), L0), Cs0), sort(Cs0, Concepts),
    once(member(N-(_-Rest), L0)).

%   Every name and its plural ("sockets", "boxes", "shelves", "batteries"; the last word of a phrase).
index_lexicon(KB) :-
    retractall(KB:lexv(_, _, _)),
    forall(KB:lex(F, R, C),
           forall(plural_phrase([F|R], [F1|R1]), ( KB:lexv(F1, R1, C) -> true ; assertz(KB:lexv(F1, R1, C)) ))).

plural_phrase(Ws, Ws).
plural_phrase(Ws, Ps) :- append(Front, [W], Ws), plural(W, P), append(Front, [P], Ps).

plural(W, P) :- atom_concat(W, s, P).
plural(W, P) :- ( sub_atom(W, _, 1, 0, E), memberchk(E, [s, x, z, o]) ; sub_atom(W, _, 2, 0, E), memberchk(E, [ch, sh]) ),
                atom_concat(W, es, P).
plural(W, P) :- atom_concat(B, y, W), sub_atom(B, _, 1, 0, L), \+ memberchk(L, [a, e, i, o, u]), atom_concat(B, ies, P).
plural(W, P) :- atom_concat(B, f, W), atom_concat(B, ves, P).
plural(W, P) :- atom_concat(B, fe, W), atom_concat(B, ves, P).
