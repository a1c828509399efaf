/*  The blocks world of thesis §5.1.2: blocks on a table in front of a manipulator (Baxter).
    Read as data like domain/default.pl (same forms), loaded after it.
*/
c('Block', 'Object', ["block", "brick", "building block", "toy block"]).
size('Block', [0.02,0.3], [0.02,0.3], [0.02,0.3]).
