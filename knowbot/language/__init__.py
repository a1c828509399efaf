"""Language: grammars with semantic output, frames, the lexicon, JSGF, and speech in and out.

Speech (``knowbot.language.speech``): offline recognition with pocketsphinx on JSGF grammars, with
out-of-grammar rejection and endpointing, and synthesis with espeak-ng.
"""
