"""The shipped knowledge base and the validation errors of bad ones."""

import copy

from esni_core.knowledge import load_knowledge_base, parse_knowledge_base
import pytest
import yaml

REQUIRED_MOVABLE = ['apple', 'banana', 'orange', 'computer', 'cloth', 'toothbrush', 'towel',
                    'cup', 'book', 'medicine', 'phone', 'remote', 'glasses', 'keys',
                    'water_bottle', 'blanket', 'newspaper']
REQUIRED_FURNITURE = ['sofa', 'tv', 'dining_table', 'fridge', 'sink', 'bathtub', 'desk',
                      'bookshelf', 'wardrobe', 'washing_machine', 'plant']


@pytest.fixture(scope='module')
def kb():
    return load_knowledge_base()


def test_six_sections_with_letters(kb):
    assert kb.section_names == ['kitchen', 'living_room', 'bedroom', 'studio', 'bathroom',
                                'balcony']
    assert [kb.sections[name].letter for name in kb.section_names] == list('KLBSWY')
    assert kb.section_by_letter('W') == 'bathroom' and kb.section_by_letter('Q') is None


def test_required_objects(kb):
    assert kb.key_objects() == {'toilet': 'bathroom', 'bed': 'bedroom', 'gas_cooker': 'kitchen'}
    for name in REQUIRED_MOVABLE:
        assert kb.object(name).movable, name
    for name in REQUIRED_FURNITURE:
        assert not kb.object(name).movable, name
    assert set(kb.objects_in_category('fruit')) == {'apple', 'banana', 'orange'}
    assert set(REQUIRED_MOVABLE) <= set(kb.movable_objects())


@pytest.mark.parametrize('word, meaning', [
    ('stove', ('object', 'gas_cooker')), ('cooker', ('object', 'gas_cooker')),
    ('laptop', ('object', 'computer')), ('clothes', ('object', 'cloth')),
    ('mug', ('object', 'cup')), ('pills', ('object', 'medicine')),
    ('cellphone', ('object', 'phone')), ('remote control', ('object', 'remote')),
    ('spectacles', ('object', 'glasses')), ('water', ('object', 'water_bottle')),
    ('washroom', ('section', 'bathroom')), ('living room', ('section', 'living_room')),
    ('fruits', ('category', 'fruit'))])
def test_vocabulary(kb, word, meaning):
    assert kb.vocabulary()[word] == meaning


def test_unknown_object_names_the_file(kb):
    with pytest.raises(KeyError, match="unknown object 'unicorn'"):
        kb.object('unicorn')


def _base():
    return {'sections': {'kitchen': {'letter': 'K', 'synonyms': ['cookhouse']},
                         'bathroom': {'letter': 'W'}},
            'categories': {'fruit': {'synonyms': ['fruits']}},
            'objects': {'toilet': {'sections': {'bathroom': 1.0}, 'key': True},
                        'apple': {'sections': {'kitchen': 0.5, 'bathroom': 0.5},
                                  'movable': True, 'category': 'fruit'}}}


def _with(path, value):
    data = copy.deepcopy(_base())
    target = data
    for key in path[:-1]:
        target = target[key]
    if value is KeyError:
        del target[path[-1]]
    else:
        target[path[-1]] = value
    return data


@pytest.mark.parametrize('data, message', [
    ([], 'expected a mapping with `sections` and `objects`'),
    (_with(('objects',), KeyError), 'expected a mapping with `sections` and `objects`'),
    (_with(('sections', 'Bad Name'), {'letter': 'Q'}), "section 'Bad Name': names are lower"),
    (_with(('sections', 'kitchen', 'letter'), 'k'),
     "section kitchen: letter 'k' must be one unused capital"),
    (_with(('sections', 'kitchen', 'letter'), 'W'),
     "section bathroom: letter 'W' must be one unused capital"),
    (_with(('sections', 'kitchen'), ['K']), "section 'kitchen': expected a mapping"),
    (_with(('sections', 'kitchen', 'synonyms'), 'cookhouse'), 'kitchen: synonyms must be a list'),
    (_with(('categories', 'fruit'), ['x']), "category 'fruit': expected a mapping"),
    (_with(('objects', 'apple', 'sections'), {}), 'object apple: `sections` must map'),
    (_with(('objects', 'apple', 'sections'), {'garage': 1.0}),
     "object apple: unknown section 'garage' \\(known: bathroom, kitchen\\)"),
    (_with(('objects', 'apple', 'sections'), {'kitchen': 0.5, 'bathroom': 0.4}),
     'object apple: section weights sum to 0.9, not 1'),
    (_with(('objects', 'apple', 'sections'), {'kitchen': 1.5}),
     'object apple: weight 1.5 for kitchen must be in \\(0, 1\\]'),
    (_with(('objects', 'apple', 'sections'), {'kitchen': True}),
     'object apple: weight True for kitchen must be in'),
    (_with(('objects', 'toilet', 'sections'), {'kitchen': 0.5, 'bathroom': 0.5}),
     'object toilet: a key object decides exactly one section'),
    (_with(('objects', 'Apple'), {'sections': {'kitchen': 1.0}}),
     "object 'Apple': expected a lower snake_case name"),
    (_with(('objects', 'apple', 'synonyms'), ['cookhouse']),
     "the word 'cookhouse' names both kitchen and apple"),
])
def test_validation_errors(data, message):
    with pytest.raises(ValueError, match='knowledge base test.yaml: ' + message):
        parse_knowledge_base(data, 'test.yaml')


def test_good_minimal_base_and_file_errors(tmp_path):
    kb = parse_knowledge_base(_base(), 'mini')
    assert kb.object('toilet').key_section == 'bathroom'
    assert kb.object('apple').key_section is None
    path = tmp_path / 'kb.yaml'
    path.write_text(yaml.safe_dump(_base(), sort_keys=False))
    assert load_knowledge_base(path).section_names == ['kitchen', 'bathroom']
    with pytest.raises(ValueError, match='cannot read knowledge base .*missing.yaml'):
        load_knowledge_base(tmp_path / 'missing.yaml')
    path.write_text('sections: [\n')
    with pytest.raises(ValueError, match='is not valid YAML'):
        load_knowledge_base(path)


def test_an_object_matches_its_name_its_category_and_a_category_that_lists_it(kb):
    assert kb.matches('banana', 'fruit', 'banana')
    assert kb.matches('banana', 'fruit', 'fruit')
    assert kb.matches('banana', '', 'fruit')  # the knowledge base lists it as a fruit
    assert not kb.matches('banana', 'fruit', 'apple')
    assert not kb.matches('cup', '', '')  # no category is no match for an empty target
