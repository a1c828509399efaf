"""Learning each user (thesis chapter 5).

§5.1, sensing descriptors: :class:`SensingDescriptor` (Table 5.1's for the blocks world; colour, size,
position for the office and home worlds: :data:`DESCRIPTOR_SETS`), :class:`DescriptorKB` (the
descriptors, what was sensed and the users' ``sd_grounding`` counts in a knowledge base), the extractor
ψ (:class:`DescriptorExtractor`), Algorithm 3 as a dialogue (:class:`ReferringDialogue`: unknown words
named, another description asked for, the words tried remembered, Bayes' rule over the counts, feedback),
and the blocks world of §5.1.2 (:class:`BlocksWorld`).

§5.2, Context-Dependent Spatial Regions: :class:`FloorGrid`, :class:`PreferenceModel` (a default density
per spatial relation, Boolean feedback mixtures combined as eq. 5.3, goal poses off the occupied cells),
:class:`Preferences` (models per user, task and parameter in the knowledge base, saved with it),
transfer (:func:`choose_model`, :func:`abstract_model` — Algorithm 4 —, :class:`RelationGraph`,
:func:`compare_layouts` for mirror images, :class:`TransferredPrior`), the experiments' rooms
(:func:`office_row`, :class:`RegionUser`) and heat maps (:func:`heat_map`).
"""
from knowbot.profile.blocks import Block, BlocksWorld, Command, SimulatedUser, default_blocks
from knowbot.profile.cdsr import (RELATIONS, DensityMap, DensityParams, Feedback, PreferenceModel, Target,
                                  default_density)
from knowbot.profile.descriptors import (BLOCKS_DESCRIPTORS, DESCRIPTOR_SETS, WORLD_DESCRIPTORS, DescriptorKB,
                                         SensingDescriptor, WordInfo, bayes_grounding, descriptor_set)
from knowbot.profile.extractor import DescriptorExtractor, ExtractedDescriptors
from knowbot.profile.grid import FloorGrid
from knowbot.profile.preferences import ModelInfo, Preferences
from knowbot.profile.referring import ElementGrounding, Outcome, ReferringDialogue
from knowbot.profile.render import heat_map, side_by_side
from knowbot.profile.rooms import USERS, OfficeRow, RegionUser, empty_grid, office_row
from knowbot.profile.transfer import (AbstractRelation, Candidate, Choice, LayoutComparison, LayoutObject,
                                      RelationGraph, RoomLayout, TransferReport, TransferredPrior, abstract_model,
                                      choose_model, compare_layouts, match_objects, transfer)

__all__ = ["AbstractRelation", "BLOCKS_DESCRIPTORS", "Block", "BlocksWorld", "Candidate", "Choice", "Command",
           "DESCRIPTOR_SETS", "DensityMap", "DensityParams", "DescriptorExtractor", "DescriptorKB",
           "ElementGrounding", "ExtractedDescriptors", "Feedback", "FloorGrid", "LayoutComparison", "LayoutObject",
           "ModelInfo", "OfficeRow", "Outcome", "PreferenceModel", "Preferences", "RELATIONS", "ReferringDialogue",
           "RegionUser", "RelationGraph", "RoomLayout", "SensingDescriptor", "SimulatedUser", "Target",
           "TransferReport", "TransferredPrior", "USERS", "WORLD_DESCRIPTORS", "WordInfo", "abstract_model",
           "bayes_grounding", "choose_model", "compare_layouts", "default_blocks", "default_density",
           "descriptor_set", "empty_grid", "heat_map", "match_objects", "office_row", "side_by_side", "transfer"]
