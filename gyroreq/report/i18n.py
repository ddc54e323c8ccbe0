"""Report wording in English, Russian (the paper's terms) and Ukrainian.

Templates call ``tr(key)`` and ``term_name(id)``; the JSON document itself stays in
English. Russian term names follow Davydov & Dudko (2017), Table 1.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from functools import cache, lru_cache
from typing import Any

from gyroreq.number_format import format_number, localize
from gyroreq.report.unit_text import quantity, unit_text

LANGUAGES = ("en", "ru", "uk")

_TERM_NAMES: dict[str, dict[str, str]] = {
    "en": {
        "bias_repeatability": "run-to-run bias",
        "in_run_bias": "in-run bias",
        "scale_factor": "scale-factor error",
        "misalignment": "axis non-orthogonality",
        "quantization": "pulse value",
        "random_walk": "random-walk coefficient",
        "g_sensitivity": "g-dependent bias",
        "rate_random_walk": "rate random walk",
        "velocity_random_walk": "velocity random walk",
        "angle_error": "indexing angle error",
        "repeatability": "bias change across a turn",
    },
    "ru": {
        "bias_repeatability": "невоспроизводимость нуля",
        "in_run_bias": "смещение нуля в запуске",
        "scale_factor": "погрешность масштаба",
        "misalignment": "неортогональность осей",
        "quantization": "цена импульса",
        "random_walk": "коэффициент случайного ухода",
        "g_sensitivity": "дрейф, зависящий от перегрузки",
        "rate_random_walk": "случайное блуждание дрейфа",
        "velocity_random_walk": "случайное блуждание скорости",
        "angle_error": "погрешность угла поворота",
        "repeatability": "изменение смещения нуля при повороте",
    },
    "uk": {
        "bias_repeatability": "невідтворюваність нуля",
        "in_run_bias": "зміщення нуля в запуску",
        "scale_factor": "похибка масштабу",
        "misalignment": "неортогональність осей",
        "quantization": "ціна імпульсу",
        "random_walk": "коефіцієнт випадкового відходу",
        "g_sensitivity": "дрейф, залежний від перевантаження",
        "rate_random_walk": "випадкове блукання дрейфу",
        "velocity_random_walk": "випадкове блукання швидкості",
        "angle_error": "похибка кута повороту",
        "repeatability": "зміна зміщення нуля під час повороту",
    },
}

_MESSAGES: dict[str, dict[str, str]] = {
    "en": {
        "plot_spec_value": "the spec: {value}",
        "sweep_note": ("The direct budget with {field} varied and everything else as in the spec; "
                       "ΔA in arcmin at {level}."),
        "plot_total": "total (RSS)",
        "plot_target": "target {target}′",
        "plot_delta_a": "ΔA, ′ ({level})",
        "reference_title": "Published values",
        "reference_summary": ("the model reproduces {reproduced} of {compared} rows within their "
                              "printed rounding"),
        "reference_not_compared": ("not compared: the published values hold for the inputs the "
                                   "spec states, and this report's differ in {fields}"),
        "published": "Published ΔA",
        "model_value": "Model ΔA",
        "reproduced": "Reproduced",
        "yes": "yes",
        "no": "no",
        "report": "Azimuth error budget",
        "operating_point": "Operating point",
        "conventions": "Conventions",
        "latitude": "Latitude φ",
        "alignment_time": "Alignment (averaging) time T",
        "procedure": "Procedure",
        "procedures": "What indexing buys",
        "procedures_note": "The same sensors, requirement and operating point under each procedure; the alignment time includes the turns (the spec's time per turn).",
        "procedures_best": "Shortest readiness time: procedure {name}.",
        "procedure_col": "Procedure",
        "dwell_col": "Dwell, s",
        "readiness_col": "Readiness time, s",
        "least_col": "Least ΔA, ′",
        "never": "never",
        "floor_z_gyro_tilt": "floor {limit}′: the z-gyro bias through the {tilt}° tilt (case-axis table, measured vertical rate)",
        "floor_terms": "floor {limit}′ from {terms}, which the procedure does not average out",
        "floor_lift": "{setting} lifts it (ready from T = {time} s)",
        "readiness_impossible": "Not assessed: gyrocompassing is impossible for these sensors (see the validity check), so no alignment time and no azimuth error means anything.",
        "table_case": "turned about the case z axis",
        "table_levelled": "turned about the local vertical (levelled table)",
        "vertical_known": "vertical Earth rate taken as known (x and y gyros)",
        "vertical_measured": "vertical rate measured (all three gyros)",
        "not_applicable": "not applicable",
        "cancels": "∞ (cancels)",
        "procedure_tolerances": "Balanced tolerances per procedure",
        "diff_title": "What changed",
        "total": "Total",
        "field_col": "Field",
        "old_col": "old",
        "new_col": "new",
        "value_old_col": "Value, old",
        "value_new_col": "Value, new",
        "tolerance_old_col": "Tolerance, old",
        "tolerance_new_col": "Tolerance, new",
        "diff_same_op": "The operating point is the same.",
        "diff_same_terms": "No term's value, ΔA or tolerance changed.",
        "sum_word": "sum",
        "no_requirement_short": "no requirement",
        "diff_worse": "worse",
        "procedures_compare": "Under each procedure",
        "procedures_compare_note": "ΔA (the requirement's combination) and readiness time of every candidate under each procedure, the spec's time per turn counted; best: the largest margin (then the shorter readiness). Candidates ranked by their best procedure; the tables above are for procedure {shown}.",
        "best_col": "Best",
        "plot_positions": "procedure {name}",
        "axis_dwell": "dwell time per position, s",
        "plot_waterfall": "The RSS built up term by term, largest first, to the total against the requirement",
        "plot_cumulative_rss": "cumulative RSS of ΔA, ′ ({level})",
        "plot_ratios": "Balanced tolerance / spec value per term (right of 1×: tighter than the balance needs; right of 10×: over-specified)",
        "plot_ratio_one": "1× (balanced)",
        "plot_ratio_limit": "{limit}× (over-specified)",
        "plot_ratio_axis": "balanced tolerance / spec value",
        "sweep_left_out": "Terms without a column",
        "sweep_left_zero": "zero over the sweep",
        "sweep_left_small": "below 1 % of the largest term's peak (peak {peak}′)",
        "plot_procedures": "Total ΔA (RSS) against the dwell time per position, for 1, 2 and 4 positions (the spec's time per turn)",
        "procedure_one": "one position",
        "procedure_many": "{n} positions ({angles}), {turns} turn(s) of {index} s, dwell {dwell} s each",
        "max_tilt": "Tilt bound θ",
        "heading": "Heading",
        "heading_worst": "worst case (ψ' = 45°)",
        "configuration": "Configuration",
        "three-axis": "three-axis (3 LG + 3 AC)",
        "single-axis": "single-axis (1 LG + 1 AC)",
        "gravity": "Gravity g",
        "earth_rate": "Earth rate Ω",
        "model": "Model",
        "axes": "Axes combination",
        "in_run_weight": "In-run bias weight w",
        "delta_a_sigma": "σ reading, ′",
        "delta_a_bound": "bound, ′",
        "reading_sigma": "the σ reading: each per-axis error an independent zero-mean variable at its 1σ (RSS over axes, a pulse count at μ/√6), totals RSS",
        "reading_bound": "the bound: systematic errors at worst signs (Σ|·| over axes), quantization at one pulse, noise terms at their RSS over axes as in the σ reading; totals a linear sum; a bound built from the inputs at {level}",
        "reading_paper": "the paper's convention (its closed forms, pulse factor √2; totals RSS)",
        "reading_is": "The requirement is judged on {reading}.",
        "overrides_note": "{overrides} override the rules of the {statistic} reading.",
        "other_reading": "Column «{column}» gives the other reading.",
        "other_readings": "Columns «{column}» and «{column2}» give the other readings.",
        "probability_of_meeting": "Probability that one unit meets it: {p} % (ΔA Gaussian with the σ reading's total).",
        "probability_of_meeting_convolution": "Probability that one unit meets it: {p} % (the distribution of ΔA convolved from the inputs' declared distributions, σ reading: normal for kσ values, uniform for bounds, triangular for pulse counts, per axis).",
        "guard_band_rule": "Decision rule with a {g} % guard band: accept when the total ≤ {threshold}′; here: **{decision}**.",
        "accept": "accept",
        "reject": "reject",
        "fill_in_plausible": "With the medians that other candidates of the same grade state for {n} of the unstated terms, the requirement would still be met: a balanced remainder is plausible.",
        "fill_in_implausible": "With the medians that other candidates of the same grade state for {n} of the unstated terms, the requirement would not be met: a balanced remainder is not plausible.",
        "fill_in_unknown": "No other candidate of the same grade states the unstated terms: no reference for the remainder.",
        "not_assessed": "not assessed",
        "no_values": "no sensor values to verify the requirement against",
        "estimator": "Estimator",
        "estimator_atan2": "atan2 (levelling from the direction of the specific force, heading from both horizontal projections)",
        "estimator_arcsin-arccos": "arcsin-arccos (the paper's)",
        "methodic_factor": "methodic factor",
        "in_run_law": "in-run law",
        "repeatability_law": "turn repeatability law",
        "repeatability_law_independent": "each stop after a turn has its own gyro bias offset from the first stop's, independent of the others; the default, taken as the conservative law: for the order 0°, 180°, 180°, 0° it gives 1.58× the cumulative law, for 2 positions the same, and for other orders it can give less",
        "repeatability_law_cumulative": "a gyro bias step at each turn, kept to the end",
        "weight_override": "given explicitly",
        "validity": "Validity",
        "validity_valid": "first order holds: the exact estimator agrees within 10 % for every term and for the worst-sign total (exact {exact}′, first order {first}′).",
        "validity_first_order_invalid": "first order does not hold: {reason}. The exact figures are in the column «{column}».",
        "validity_rows_marked": "Rows marked {mark}: the terms for which first order does not hold alone (the exact figure more than 10 % off, or none).",
        "validity_impossible": "{reason}. No azimuth error is given: none would mean anything.",
        "validity_valid_population": "first order holds: the exact estimator agrees within 10 % for every term and, over the population of units, in RMS (1σ: exact {exact}′, first order {first}′, ratio {ratio}, standard error {se}).",
        "validity_fraction": "Units whose horizontal-rate error leaves the azimuth undetermined: {p} % (above {limit} % gyrocompassing is impossible).",
        "delta_a_exact": "ΔA exact, ′",
        "impossible": "gyrocompassing impossible",
        "quantization": "Quantization",
        "level_note": "ΔA is the first-order azimuth error of each term alone, at {level}; "
                      "totals combine the terms as RSS and as a linear sum.",
        "gyros": "Laser gyros (LG)",
        "accels": "Accelerometers (AC)",
        "error": "Error",
        "id": "Id",
        "value": "Value",
        "delta_a": "ΔA, ′ ({level})",
        "share": "Share of variance",
        "total_rss": "Total, RSS",
        "total_sum": "Total, linear sum",
        "requirement": "Requirement",
        "verdict": "Verdict",
        "met": "met",
        "not_met": "NOT met",
        "margin": "margin",
        "exceeded_by": "exceeded by",
        "no_requirement": "No requirement given: no verdict.",
        "notes": "Notes",
        "warning": "Warning",
        "not_given": "not given",
        "values_from": "Where the values come from",
        "value_from_datasheet": "{mark} from the datasheet {file} ({groups})",
        "value_from_spec": "unmarked: from the spec",
        "value_from_none": "“not given”: neither a datasheet nor the spec gives a value (counted as zero)",
        "plot_contributions": "Contribution of each term (share of the RSS variance) against the target",
        "plot_time": "ΔA against alignment time: total and noise terms",
        "plot_latitude": "ΔA against latitude",
        "axis_time": "alignment time T, s",
        "axis_latitude": "latitude φ, °",
        "overspecified": "over-specified more than 10×",
        "tolerance": "Balanced tolerance",
        "ratio": "Ratio tolerance/value",
        "single_term": "Single-term tolerance",
        "alloc_delta_a": "ΔA at tolerance, ′",
        "alloc_basis": "ΔA ≤ {target}′ {combine}, {level}, {objective}",
        "ratio_basis": "> 1: the spec is tighter than needed",
        "single_term_basis": "alone uses the whole {target}′",
        "binding_min": "floor",
        "binding_max": "ceiling",
        "binding_fixed": "held",
        "allocation": "Balanced allocation",
        "allocation_failed": "The allocation failed:",
        "allocation_failed_shown": "This report is the direct budget only; the balanced tolerances could not be computed (exit code {code}).",
        "allocation_summary": "Solved by the {method} path, objective `{objective}`: the "
                              "tolerances' combined error is {total}′ ({combine}, {level}); "
                              "budget shadow price {price} (∂Σw·log x/∂log target).",
        "scenario": "Scenario",
        "scenario_total": "Total at the tolerances, ′",
        "binding_scenario": "binding",
        "readiness": "Readiness time",
        "readiness_found": "The spec's sensors meet ΔA ≤ {target}′ ({combine}) from T = {time} s "
                           "({minutes} min) on; as T → ∞, ΔA → {limit}′.",
        "readiness_none": "No alignment time meets ΔA ≤ {target}′ ({combine}): the terms that do not "
                          "average out alone give {limit}′.",
        "alignment_time_col": "T, s",
        "generated": "Generated by gyroreq {version}",
        "provenance_line": "Generated by {tool} from the spec of SHA-256 {sha}; method: {reference}.",
        "whatif": "What-if",
        "whatif_note": ("Change any value and the first-order budget follows at once: "
                        "ΔA = s·x with each term's sensitivity s at this operating point, at "
                        "{level}; totals as RSS and as a linear sum, the verdict on the "
                        "requirement's combination ({combine}). Enter a value in the unit shown, at the level "
                        "shown; a term not given starts at 0. Worked out in this page: the "
                        "validity check and the allocation are not re-run."),
        "whatif_value": "What-if value",
        "whatif_unit": "Unit",
        "whatif_no_input": "no unit to enter it in",
        "whatif_reset": "Back to the spec's values",
        "whatif_invalid": "Enter a number in every field.",
    },
    "ru": {
        "plot_spec_value": "по ТЗ: {value}",
        "sweep_note": ("Прямая задача при изменении {field}, остальное — как в спецификации; "
                       "ΔA в угловых минутах, уровень {level}."),
        "plot_total": "итого (СКО)",
        "plot_target": "требование {target}′",
        "plot_delta_a": "ΔA, угл. мин ({level})",
        "reference_title": "Опубликованные значения",
        "reference_summary": "модель воспроизводит {reproduced} из {compared} строк в пределах округления",
        "reference_not_compared": ("не сравниваются: опубликованные значения относятся к исходным "
                                   "данным спецификации, а в этом отчёте отличаются {fields}"),
        "published": "Опубликованное ΔA",
        "model_value": "ΔA по модели",
        "reproduced": "Воспроизведено",
        "yes": "да",
        "no": "нет",
        "report": "Бюджет ошибки определения азимута",
        "operating_point": "Условия",
        "conventions": "Соглашения",
        "latitude": "Широта φ",
        "alignment_time": "Время осреднения T",
        "procedure": "Процедура",
        "procedure_one": "одно положение",
        "procedures": "Что даёт переориентация",
        "procedures_note": "Те же датчики, требование и условия при каждой процедуре; время выставки включает повороты (время поворота из ТЗ).",
        "procedures_best": "Наименьшее время готовности: процедура {name}.",
        "procedure_col": "Процедура",
        "dwell_col": "Осреднение, с",
        "readiness_col": "Время готовности, с",
        "least_col": "Наименьшая ΔA, ′",
        "never": "никогда",
        "floor_z_gyro_tilt": "предел {limit}′: смещение нуля гироскопа z через наклон {tilt}° (поворот вокруг оси z корпуса, вертикальная угловая скорость измеряется)",
        "floor_terms": "предел {limit}′: неусредняемые погрешности — {terms}",
        "floor_lift": "{setting} снимает предел (готовность с T = {time} с)",
        "readiness_impossible": "Не оценивается: с этими датчиками гирокомпасирование невозможно (см. проверку применимости), поэтому ни время выставки, ни ошибка азимута не имеют смысла.",
        "table_case": "поворот вокруг оси z корпуса",
        "table_levelled": "поворот вокруг местной вертикали (горизонтированный стол)",
        "vertical_known": "вертикальная составляющая угловой скорости Земли известна (гироскопы x и y)",
        "vertical_measured": "вертикальная угловая скорость измеряется (три гироскопа)",
        "not_applicable": "неприменима",
        "cancels": "∞ (компенсируется)",
        "procedure_tolerances": "Сбалансированные допуски по процедурам",
        "diff_title": "Что изменилось",
        "total": "Итого",
        "field_col": "Поле",
        "old_col": "было",
        "new_col": "стало",
        "value_old_col": "Значение, было",
        "value_new_col": "Значение, стало",
        "tolerance_old_col": "Допуск, было",
        "tolerance_new_col": "Допуск, стало",
        "diff_same_op": "Условия выставки не изменились.",
        "diff_same_terms": "Значения, ΔA и допуски составляющих не изменились.",
        "sum_word": "сумма",
        "no_requirement_short": "нет требования",
        "diff_worse": "хуже",
        "procedures_compare": "При каждой процедуре",
        "procedures_compare_note": "ΔA (по правилу требования) и время готовности каждого кандидата при каждой процедуре с учётом времени поворотов; лучшая: наибольший запас (затем меньшее время готовности). Кандидаты упорядочены по лучшей процедуре; таблицы выше относятся к процедуре {shown}.",
        "best_col": "Лучшая",
        "plot_positions": "процедура {name}",
        "axis_dwell": "время осреднения в положении, с",
        "plot_waterfall": "Накопление СКО по составляющим, от наибольшей, до итога в сравнении с требованием",
        "plot_cumulative_rss": "накопленное СКО ΔA, ′ ({level})",
        "plot_ratios": "Сбалансированный допуск / значение ТЗ по составляющим (правее 1×: жёстче, чем нужно для баланса; правее 10×: завышено)",
        "plot_ratio_one": "1× (баланс)",
        "plot_ratio_limit": "{limit}× (завышено)",
        "plot_ratio_axis": "сбалансированный допуск / значение ТЗ",
        "sweep_left_out": "Составляющие без столбца",
        "sweep_left_zero": "нулевые во всём диапазоне",
        "sweep_left_small": "меньше 1 % пика наибольшей составляющей (пик {peak}′)",
        "plot_procedures": "Суммарная ΔA (СКО) в зависимости от времени осреднения в положении для 1, 2 и 4 положений",
        "procedure_many": "{n} положения ({angles}), поворотов {turns} по {index} с, осреднение {dwell} с в каждом",
        "max_tilt": "Наклон не более θ",
        "heading": "Курс",
        "heading_worst": "наихудший (ψ' = 45°)",
        "configuration": "Состав",
        "three-axis": "трёхосный (3 ЛГ + 3 АК)",
        "single-axis": "одноосный (1 ЛГ + 1 АК)",
        "gravity": "Ускорение силы тяжести g",
        "earth_rate": "Угловая скорость Земли Ω",
        "model": "Модель",
        "axes": "Сложение по осям",
        "in_run_weight": "Вес смещения нуля в запуске w",
        "delta_a_sigma": "по СКО, ′",
        "delta_a_bound": "граница, ′",
        "reading_sigma": "оценка по СКО: каждая погрешность по каждой оси — независимая центрированная величина с её СКО (СКО по осям, квантование μ/√6), итоги — СКО",
        "reading_bound": "граница: систематические погрешности с наихудшими знаками (Σ|·| по осям), квантование — один импульс, шумы — СКО по осям, как в оценке по СКО; итоги — линейная сумма; граница, построенная из значений {level}",
        "reading_paper": "соглашение статьи (её формулы, коэффициент квантования √2; итоги — СКО)",
        "reading_is": "Требование проверяется по оценке: {reading}.",
        "overrides_note": "{overrides} заменяют правила оценки «{statistic}».",
        "other_reading": "Столбец «{column}» даёт другую оценку.",
        "other_readings": "Столбцы «{column}» и «{column2}» дают другие оценки.",
        "probability_of_meeting": "Вероятность выполнения для одного изделия: {p} % (ΔA гауссова с итогом оценки по СКО).",
        "probability_of_meeting_convolution": "Вероятность выполнения для одного изделия: {p} % (распределение ΔA — свёртка заявленных распределений входных величин, оценка по СКО: нормальное для значений kσ, равномерное для границ, треугольное для счёта импульсов, по каждой оси).",
        "guard_band_rule": "Правило решения с защитной полосой {g} %: принять, если итог ≤ {threshold}′; здесь: **{decision}**.",
        "accept": "принять",
        "reject": "отклонить",
        "fill_in_plausible": "С медианами, указанными другими кандидатами того же класса для {n} неуказанных погрешностей, требование по-прежнему выполняется: сбалансированный остаток правдоподобен.",
        "fill_in_implausible": "С медианами, указанными другими кандидатами того же класса для {n} неуказанных погрешностей, требование не выполняется: сбалансированный остаток неправдоподобен.",
        "fill_in_unknown": "Ни один другой кандидат того же класса не указывает недостающие погрешности: опоры для остатка нет.",
        "not_assessed": "не оценено",
        "no_values": "нет значений погрешностей датчиков для проверки требования",
        "estimator": "Алгоритм",
        "estimator_atan2": "atan2 (горизонтирование по направлению кажущегося ускорения, азимут по обеим горизонтальным проекциям)",
        "estimator_arcsin-arccos": "arcsin-arccos (алгоритм статьи)",
        "methodic_factor": "методический коэффициент",
        "in_run_law": "закон дрейфа в запуске",
        "repeatability_law": "закон изменения смещения нуля при поворотах",
        "repeatability_law_independent": "у каждой остановки после поворота своё отклонение смещения нуля гироскопа от смещения первой остановки, независимое от других; принят по умолчанию как консервативный: для порядка 0°, 180°, 180°, 0° он даёт в 1,58 раза больше накопительного закона, для 2 положений столько же, а для других порядков может дать меньше",
        "repeatability_law_cumulative": "при каждом повороте смещение нуля гироскопа меняется скачком и сохраняется до конца",
        "weight_override": "задан явно",
        "validity": "Применимость",
        "validity_valid": "первое приближение применимо: точный расчёт совпадает в пределах 10 % для каждой погрешности и для суммы наихудших знаков (точно {exact}′, первое приближение {first}′).",
        "validity_first_order_invalid": "первое приближение неприменимо: {reason}. Точные значения — в столбце «{column}».",
        "validity_rows_marked": "Строки, отмеченные {mark}, — погрешности, для которых первое приближение неприменимо и по отдельности (точное значение отличается более чем на 10 % или не существует).",
        "validity_impossible": "{reason}. Ошибка азимута не приводится: она не имела бы смысла.",
        "validity_valid_population": "первое приближение применимо: точный расчёт совпадает в пределах 10 % для каждой погрешности и, по совокупности приборов, по СКО (1σ: точно {exact}′, первое приближение {first}′, отношение {ratio}, стандартная ошибка {se}).",
        "validity_fraction": "Доля приборов, у которых ошибка горизонтальной составляющей скорости делает азимут неопределённым: {p} % (свыше {limit} % гирокомпасирование невозможно).",
        "delta_a_exact": "ΔA точно, ′",
        "impossible": "гирокомпасирование невозможно",
        "quantization": "Квантование",
        "level_note": "ΔA — ошибка азимута первого порядка от каждой погрешности отдельно, "
                      "уровень {level}; итог — среднеквадратическая и арифметическая сумма.",
        "gyros": "Лазерные гироскопы (ЛГ)",
        "accels": "Акселерометры (АК)",
        "error": "Погрешность",
        "id": "Код",
        "value": "Значение",
        "delta_a": "ΔA, ′ ({level})",
        "share": "Доля дисперсии",
        "total_rss": "Итого, СКО",
        "total_sum": "Итого, арифметическая сумма",
        "requirement": "Требование",
        "verdict": "Вывод",
        "met": "выполнено",
        "not_met": "НЕ выполнено",
        "margin": "запас",
        "exceeded_by": "превышено на",
        "no_requirement": "Требование не задано: вывода нет.",
        "notes": "Примечания",
        "warning": "Предупреждение",
        "not_given": "не задано",
        "values_from": "Откуда взяты значения",
        "value_from_datasheet": "{mark} из технического описания {file} ({groups})",
        "value_from_spec": "без отметки: из ТЗ",
        "value_from_none": "«не задано»: значения нет ни в техническом описании, ни в ТЗ (считается равным нулю)",
        "plot_contributions": "Вклад каждой погрешности (доля дисперсии) и требование",
        "plot_time": "ΔA в зависимости от времени осреднения: итог и шумовые составляющие",
        "plot_latitude": "ΔA в зависимости от широты",
        "axis_time": "время осреднения T, с",
        "axis_latitude": "широта φ, град",
        "overspecified": "требование завышено более чем в 10 раз",
        "tolerance": "Согласованный допуск",
        "ratio": "Допуск/значение",
        "single_term": "Допуск одной погрешности",
        "alloc_delta_a": "ΔA при допуске, ′",
        "alloc_basis": "ΔA ≤ {target}′ {combine}, {level}, {objective}",
        "ratio_basis": "> 1: ТЗ строже необходимого",
        "single_term_basis": "одна исчерпывает все {target}′",
        "binding_min": "нижняя граница",
        "binding_max": "верхняя граница",
        "binding_fixed": "фиксировано",
        "allocation": "Согласованное распределение",
        "allocation_failed": "Распределение не вычислено:",
        "allocation_failed_shown": "Отчёт содержит только прямой бюджет ошибок; согласованные допуски вычислить не удалось (код выхода {code}).",
        "allocation_summary": "Решение {method}, критерий «{objective}»: суммарная ошибка при допусках "
                              "{total}′ ({combine}, {level}); теневая цена бюджета {price} (∂Σw·log "
                              "x/∂log требования).",
        "scenario": "Вариант условий",
        "scenario_total": "Итого при допусках, ′",
        "binding_scenario": "определяющий",
        "readiness": "Время готовности",
        "readiness_found": "Датчики ТЗ обеспечивают ΔA ≤ {target}′ ({combine}) начиная с T = {time} с "
                           "({minutes} мин); при T → ∞ ΔA → {limit}′.",
        "readiness_none": "Ни при каком времени осреднения ΔA ≤ {target}′ ({combine}) не достигается: "
                          "неусредняемые погрешности сами дают {limit}′.",
        "alignment_time_col": "T, с",
        "generated": "Сформировано gyroreq {version}",
        "provenance_line": "Сформировано {tool} по ТЗ с SHA-256 {sha}; метод: {reference}.",
        "whatif": "Что если",
        "whatif_note": ("Измените любое значение — бюджет первого порядка пересчитается сразу: "
                        "ΔA = s·x с чувствительностью s каждой погрешности в этой рабочей точке, "
                        "уровень {level}; итоги — СКО и арифметическая сумма, вывод — по "
                        "комбинации требования ({combine}). Значение вводится в указанных "
                        "единицах и на указанном уровне; незаданная погрешность начинается с 0. "
                        "Расчёт выполняется на этой странице: проверка применимости и "
                        "распределение допусков не пересчитываются."),
        "whatif_value": "Значение (что если)",
        "whatif_unit": "Единицы",
        "whatif_no_input": "нет единиц для ввода",
        "whatif_reset": "Вернуть значения ТЗ",
        "whatif_invalid": "Введите число в каждое поле.",
    },
    "uk": {
        "plot_spec_value": "за ТЗ: {value}",
        "sweep_note": ("Пряма задача при зміні {field}, решта — як у специфікації; "
                       "ΔA у кутових хвилинах, рівень {level}."),
        "plot_total": "разом (СКВ)",
        "plot_target": "вимога {target}′",
        "plot_delta_a": "ΔA, кут. хв ({level})",
        "reference_title": "Опубліковані значення",
        "reference_summary": "модель відтворює {reproduced} з {compared} рядків у межах округлення",
        "reference_not_compared": ("не порівнюються: опубліковані значення стосуються вихідних "
                                   "даних специфікації, а в цьому звіті відрізняються {fields}"),
        "published": "Опубліковане ΔA",
        "model_value": "ΔA за моделлю",
        "reproduced": "Відтворено",
        "yes": "так",
        "no": "ні",
        "report": "Бюджет похибки визначення азимута",
        "operating_point": "Умови",
        "conventions": "Домовленості",
        "latitude": "Широта φ",
        "alignment_time": "Час осереднення T",
        "procedure": "Процедура",
        "procedure_one": "одне положення",
        "procedures": "Що дає переорієнтація",
        "procedures_note": "Ті самі датчики, вимога й умови за кожної процедури; час виставки включає повороти (час повороту з ТЗ).",
        "procedures_best": "Найменший час готовності: процедура {name}.",
        "procedure_col": "Процедура",
        "dwell_col": "Осереднення, с",
        "readiness_col": "Час готовності, с",
        "least_col": "Найменша ΔA, ′",
        "never": "ніколи",
        "floor_z_gyro_tilt": "межа {limit}′: зміщення нуля гіроскопа z через нахил {tilt}° (поворот навколо осі z корпусу, вертикальна кутова швидкість вимірюється)",
        "floor_terms": "межа {limit}′: неусереднювані похибки — {terms}",
        "floor_lift": "{setting} знімає межу (готовність з T = {time} с)",
        "readiness_impossible": "Не оцінюється: з цими датчиками гірокомпасування неможливе (див. перевірку застосовності), тому ні час виставки, ні похибка азимута не мають сенсу.",
        "table_case": "поворот навколо осі z корпусу",
        "table_levelled": "поворот навколо місцевої вертикалі (горизонтований стіл)",
        "vertical_known": "вертикальна складова кутової швидкості Землі відома (гіроскопи x і y)",
        "vertical_measured": "вертикальна кутова швидкість вимірюється (три гіроскопи)",
        "not_applicable": "незастосовна",
        "cancels": "∞ (компенсується)",
        "procedure_tolerances": "Збалансовані допуски за процедурами",
        "diff_title": "Що змінилося",
        "total": "Разом",
        "field_col": "Поле",
        "old_col": "було",
        "new_col": "стало",
        "value_old_col": "Значення, було",
        "value_new_col": "Значення, стало",
        "tolerance_old_col": "Допуск, було",
        "tolerance_new_col": "Допуск, стало",
        "diff_same_op": "Умови виставки не змінилися.",
        "diff_same_terms": "Значення, ΔA і допуски складових не змінилися.",
        "sum_word": "сума",
        "no_requirement_short": "немає вимоги",
        "diff_worse": "гірше",
        "procedures_compare": "За кожної процедури",
        "procedures_compare_note": "ΔA (за правилом вимоги) і час готовності кожного кандидата за кожної процедури з урахуванням часу поворотів; найкраща: найбільший запас (потім менший час готовності). Кандидати впорядковані за найкращою процедурою; таблиці вище стосуються процедури {shown}.",
        "best_col": "Найкраща",
        "plot_positions": "процедура {name}",
        "axis_dwell": "час осереднення в положенні, с",
        "plot_waterfall": "Накопичення СКВ за складовими, від найбільшої, до підсумку порівняно з вимогою",
        "plot_cumulative_rss": "накопичене СКВ ΔA, ′ ({level})",
        "plot_ratios": "Збалансований допуск / значення ТЗ за складовими (правіше 1×: жорсткіше, ніж потрібно для балансу; правіше 10×: завищено)",
        "plot_ratio_one": "1× (баланс)",
        "plot_ratio_limit": "{limit}× (завищено)",
        "plot_ratio_axis": "збалансований допуск / значення ТЗ",
        "sweep_left_out": "Складові без стовпця",
        "sweep_left_zero": "нульові в усьому діапазоні",
        "sweep_left_small": "менше 1 % піку найбільшої складової (пік {peak}′)",
        "plot_procedures": "Сумарна ΔA (СКВ) залежно від часу осереднення в положенні для 1, 2 і 4 положень",
        "procedure_many": "{n} положення ({angles}), поворотів {turns} по {index} с, осереднення {dwell} с у кожному",
        "max_tilt": "Нахил не більше θ",
        "heading": "Курс",
        "heading_worst": "найгірший (ψ' = 45°)",
        "configuration": "Склад",
        "three-axis": "трьохосьовий (3 ЛГ + 3 АК)",
        "single-axis": "одноосьовий (1 ЛГ + 1 АК)",
        "gravity": "Прискорення сили тяжіння g",
        "earth_rate": "Кутова швидкість Землі Ω",
        "model": "Модель",
        "axes": "Додавання по осях",
        "in_run_weight": "Вага зміщення нуля в запуску w",
        "delta_a_sigma": "за СКВ, ′",
        "delta_a_bound": "межа, ′",
        "reading_sigma": "оцінка за СКВ: кожна похибка по кожній осі — незалежна центрована величина з її СКВ (СКВ по осях, квантування μ/√6), підсумки — СКВ",
        "reading_bound": "межа: систематичні похибки з найгіршими знаками (Σ|·| по осях), квантування — один імпульс, шуми — СКВ по осях, як в оцінці за СКВ; підсумки — лінійна сума; межа, побудована зі значень {level}",
        "reading_paper": "угода статті (її формули, коефіцієнт квантування √2; підсумки — СКВ)",
        "reading_is": "Вимогу перевіряють за оцінкою: {reading}.",
        "overrides_note": "{overrides} замінюють правила оцінки «{statistic}».",
        "other_reading": "Стовпець «{column}» дає іншу оцінку.",
        "other_readings": "Стовпці «{column}» і «{column2}» дають інші оцінки.",
        "probability_of_meeting": "Імовірність виконання для одного виробу: {p} % (ΔA гауссова з підсумком оцінки за СКВ).",
        "probability_of_meeting_convolution": "Імовірність виконання для одного виробу: {p} % (розподіл ΔA — згортка заявлених розподілів вхідних величин, оцінка за СКВ: нормальний для значень kσ, рівномірний для меж, трикутний для лічби імпульсів, за кожною віссю).",
        "guard_band_rule": "Правило рішення із захисною смугою {g} %: прийняти, якщо підсумок ≤ {threshold}′; тут: **{decision}**.",
        "accept": "прийняти",
        "reject": "відхилити",
        "fill_in_plausible": "З медіанами, вказаними іншими кандидатами того ж класу для {n} невказаних похибок, вимога все ще виконується: збалансований залишок правдоподібний.",
        "fill_in_implausible": "З медіанами, вказаними іншими кандидатами того ж класу для {n} невказаних похибок, вимога не виконується: збалансований залишок неправдоподібний.",
        "fill_in_unknown": "Жоден інший кандидат того ж класу не вказує відсутніх похибок: опори для залишку немає.",
        "not_assessed": "не оцінено",
        "no_values": "немає значень похибок датчиків для перевірки вимоги",
        "estimator": "Алгоритм",
        "estimator_atan2": "atan2 (горизонтування за напрямком уявного прискорення, азимут за обома горизонтальними проєкціями)",
        "estimator_arcsin-arccos": "arcsin-arccos (алгоритм статті)",
        "methodic_factor": "методичний коефіцієнт",
        "in_run_law": "закон дрейфу в запуску",
        "repeatability_law": "закон зміни зміщення нуля під час поворотів",
        "repeatability_law_independent": "кожна зупинка після повороту має власне відхилення зміщення нуля гіроскопа від зміщення першої зупинки, незалежне від інших; прийнятий за замовчуванням як консервативний: для порядку 0°, 180°, 180°, 0° він дає в 1,58 раза більше за накопичувальний закон, для 2 положень стільки ж, а для інших порядків може дати менше",
        "repeatability_law_cumulative": "під час кожного повороту зміщення нуля гіроскопа змінюється стрибком і зберігається до кінця",
        "weight_override": "задано явно",
        "validity": "Застосовність",
        "validity_valid": "перше наближення застосовне: точний розрахунок збігається в межах 10 % для кожної похибки і для суми найгірших знаків (точно {exact}′, перше наближення {first}′).",
        "validity_first_order_invalid": "перше наближення незастосовне: {reason}. Точні значення — у стовпці «{column}».",
        "validity_rows_marked": "Рядки, позначені {mark}, — похибки, для яких перше наближення незастосовне й окремо (точне значення відрізняється більш ніж на 10 % або не існує).",
        "validity_impossible": "{reason}. Похибка азимута не наводиться: вона не мала б сенсу.",
        "validity_valid_population": "перше наближення застосовне: точний розрахунок збігається в межах 10 % для кожної похибки і, за сукупністю приладів, за СКВ (1σ: точно {exact}′, перше наближення {first}′, відношення {ratio}, стандартна похибка {se}).",
        "validity_fraction": "Частка приладів, у яких похибка горизонтальної складової швидкості робить азимут невизначеним: {p} % (понад {limit} % гірокомпасування неможливе).",
        "delta_a_exact": "ΔA точно, ′",
        "impossible": "гірокомпасування неможливе",
        "quantization": "Квантування",
        "level_note": "ΔA — похибка азимута першого порядку від кожної похибки окремо, "
                      "рівень {level}; підсумок — середньоквадратична та арифметична сума.",
        "gyros": "Лазерні гіроскопи (ЛГ)",
        "accels": "Акселерометри (АК)",
        "error": "Похибка",
        "id": "Код",
        "value": "Значення",
        "delta_a": "ΔA, ′ ({level})",
        "share": "Частка дисперсії",
        "total_rss": "Разом, СКВ",
        "total_sum": "Разом, арифметична сума",
        "requirement": "Вимога",
        "verdict": "Висновок",
        "met": "виконано",
        "not_met": "НЕ виконано",
        "margin": "запас",
        "exceeded_by": "перевищено на",
        "no_requirement": "Вимогу не задано: висновку немає.",
        "notes": "Примітки",
        "warning": "Попередження",
        "not_given": "не задано",
        "values_from": "Звідки взято значення",
        "value_from_datasheet": "{mark} з технічного опису {file} ({groups})",
        "value_from_spec": "без позначки: з ТЗ",
        "value_from_none": "«не задано»: значення немає ні в технічному описі, ні в ТЗ (вважається нульовим)",
        "plot_contributions": "Внесок кожної похибки (частка дисперсії) та вимога",
        "plot_time": "ΔA залежно від часу осереднення: підсумок і шумові складові",
        "plot_latitude": "ΔA залежно від широти",
        "axis_time": "час осереднення T, с",
        "axis_latitude": "широта φ, град",
        "overspecified": "вимогу завищено більш ніж у 10 разів",
        "tolerance": "Узгоджений допуск",
        "ratio": "Допуск/значення",
        "single_term": "Допуск однієї похибки",
        "alloc_delta_a": "ΔA при допуску, ′",
        "alloc_basis": "ΔA ≤ {target}′ {combine}, {level}, {objective}",
        "ratio_basis": "> 1: ТЗ суворіше за необхідне",
        "single_term_basis": "одна вичерпує всі {target}′",
        "binding_min": "нижня межа",
        "binding_max": "верхня межа",
        "binding_fixed": "фіксовано",
        "allocation": "Узгоджений розподіл",
        "allocation_failed": "Розподіл не обчислено:",
        "allocation_failed_shown": "Звіт містить лише прямий бюджет похибок; узгоджені допуски обчислити не вдалося (код виходу {code}).",
        "allocation_summary": "Розв'язок {method}, критерій «{objective}»: сумарна похибка при допусках "
                              "{total}′ ({combine}, {level}); тіньова ціна бюджету {price} (∂Σw·log "
                              "x/∂log вимоги).",
        "scenario": "Варіант умов",
        "scenario_total": "Разом при допусках, ′",
        "binding_scenario": "визначальний",
        "readiness": "Час готовності",
        "readiness_found": "Датчики ТЗ забезпечують ΔA ≤ {target}′ ({combine}) починаючи з T = {time} с "
                           "({minutes} хв); при T → ∞ ΔA → {limit}′.",
        "readiness_none": "За жодного часу осереднення ΔA ≤ {target}′ ({combine}) не досягається: "
                          "неусереднювані похибки самі дають {limit}′.",
        "alignment_time_col": "T, с",
        "generated": "Сформовано gyroreq {version}",
        "provenance_line": "Сформовано {tool} за ТЗ з SHA-256 {sha}; метод: {reference}.",
        "whatif": "Що якщо",
        "whatif_note": ("Змініть будь-яке значення — бюджет першого порядку перерахується одразу: "
                        "ΔA = s·x з чутливістю s кожної похибки в цій робочій точці, рівень "
                        "{level}; підсумки — СКВ та арифметична сума, висновок — за комбінацією "
                        "вимоги ({combine}). Значення вводиться в зазначених одиницях і на "
                        "зазначеному рівні; незадана похибка починається з 0. Розрахунок "
                        "виконується на цій сторінці: перевірка застосовності та розподіл "
                        "допусків не перераховуються."),
        "whatif_value": "Значення (що якщо)",
        "whatif_unit": "Одиниці",
        "whatif_no_input": "немає одиниць для введення",
        "whatif_reset": "Повернути значення ТЗ",
        "whatif_invalid": "Введіть число в кожне поле.",
    },
}


_COMPARE_MESSAGES: dict[str, dict[str, str]] = {
    # Wording of the ``gyroreq compare`` page (templates/compare.*.j2), merged into _MESSAGES.
    "en": {
        "compare_title": "Datasheet comparison",
        "unit_s": "s",
        "compare_summary": "{met} of {total} candidates meet it.",
        "compare_summary_partial": "{met} of {total} candidates meet it on every term; {partial} more only on the terms their datasheets state (partial).",
        "compare_best": "Best: {name}.",
        "compare_level_note": "Every datasheet value is converted to {level} before it is combined; "
                              "ΔA is the first-order azimuth error of each term alone.",
        "balanced_tolerances": "Balanced tolerances",
        "scenarios": "Scenarios",
        "scenarios_note": "Every candidate is judged on its worst scenario.",
        "ranking": "Ranking by margin",
        "candidate": "Candidate",
        "grade_technology": "Grade, technology",
        "total_col": "ΔA, ′ ({level}, {combine})",
        "margin_col": "Margin, ′",
        "dominant_term": "Dominant term",
        "ready_after_col": "Ready after",
        "not_assessed_col": "Not assessed",
        "n_of_m": "{n} of {m}",
        "partial_headline": "partial: {n} of {m} terms not stated",
        "not_met_plain": "not met",
        "partial": "partial",
        "never": "never",
        "ranking_note": "“Ready after”: the shortest alignment time at which the candidate meets the "
                        "requirement on its assessed terms (“never”: the terms that do not average "
                        "out already exceed it, up to 10⁷ s). “Partial”: some terms are not stated by "
                        "the datasheet, so the verdict covers the assessed terms only and ΔA is a "
                        "lower bound.",
        "plot_compare": "Total ΔA of each candidate ({level}, {combine}, log scale) against the "
                        "requirement; “≥”: partial assessment, a lower bound",
        "plot_requirement": "requirement {target}′",
        "sources": "Sources",
        "group_gyro": "gyros",
        "group_accel": "accelerometers",
        "group_gyro_title": "Gyros",
        "group_accel_title": "Accelerometers",
        "values_read_from": "values read from",
        "datasheet_file": "Datasheet file",
        "candidate_total": "Total {rss}′ RSS, {sum}′ linear sum",
        "binding_scenario_is": "binding scenario: {name}",
        "meets": "meets",
        "does_not_meet": "does not meet",
        "the_requirement": "the {target}′ requirement",
        "ready_after": "Ready after {time} s ({minutes} min).",
        "ready_never": "No alignment time up to 10⁷ s meets it.",
        "partial_note": "Partial assessment: the verdict covers the assessed terms only.",
        "as_published": "As published",
        "level_kind": "Level, kind",
        "value_at": "Value ({level})",
        "times_tolerance": "× tolerance",
        "not_stated": "not stated",
        "exceeding_title": "Exceeds its balanced tolerance",
        "not_assessed_title": "Not assessed ({left}′ of the budget left for them together)",
        "not_assessed_none_left": "Not assessed (the assessed terms already use the whole budget)",
        "exceeding_legend": "highlighted: × tolerance > 1",
        "warnings": "Warnings",
    },
    "ru": {
        "compare_title": "Сравнение датчиков по техническим описаниям",
        "unit_s": "с",
        "compare_summary": "Требованию удовлетворяют {met} из {total} кандидатов.",
        "compare_summary_partial": "Требованию по всем погрешностям удовлетворяют {met} из {total} кандидатов; ещё {partial} — только по погрешностям, указанным в их паспортах (частично).",
        "compare_best": "Лучший: {name}.",
        "compare_level_note": "Каждое значение из описания перед сложением приводится к уровню "
                              "{level}; ΔA — ошибка азимута первого порядка от каждой погрешности "
                              "отдельно.",
        "balanced_tolerances": "Согласованные допуски",
        "scenarios": "Варианты условий",
        "scenarios_note": "Каждый кандидат оценивается по наихудшему варианту.",
        "ranking": "Ранжирование по запасу",
        "candidate": "Кандидат",
        "grade_technology": "Класс, технология",
        "total_col": "ΔA, ′ ({level}, {combine})",
        "margin_col": "Запас, ′",
        "dominant_term": "Основная погрешность",
        "ready_after_col": "Время готовности",
        "not_assessed_col": "Не оценено",
        "n_of_m": "{n} из {m}",
        "partial_headline": "частично: {n} из {m} погрешностей не указаны",
        "not_met_plain": "не выполнено",
        "partial": "частично",
        "never": "никогда",
        "ranking_note": "«Время готовности» — наименьшее время осреднения, при котором кандидат "
                        "удовлетворяет требованию по оценённым погрешностям («никогда» — "
                        "неусредняемые погрешности превышают его при любом времени до 10⁷ с). "
                        "«Частично» — описание задаёт не все погрешности: вывод относится только к "
                        "оценённым, ΔA — оценка снизу.",
        "plot_compare": "Суммарная ΔA каждого кандидата ({level}, {combine}, логарифмическая шкала) "
                        "и требование; «≥» — частичная оценка, оценка снизу",
        "plot_requirement": "требование {target}′",
        "sources": "Источники",
        "group_gyro": "гироскопы",
        "group_accel": "акселерометры",
        "group_gyro_title": "Гироскопы",
        "group_accel_title": "Акселерометры",
        "values_read_from": "значения взяты из",
        "datasheet_file": "Файл описания",
        "candidate_total": "Итого {rss}′ СКО, {sum}′ арифметическая сумма",
        "binding_scenario_is": "определяющий вариант: {name}",
        "meets": "удовлетворяет",
        "does_not_meet": "не удовлетворяет",
        "the_requirement": "требованию {target}′",
        "ready_after": "Готовность через {time} с ({minutes} мин).",
        "ready_never": "Ни при каком времени осреднения до 10⁷ с требование не выполняется.",
        "partial_note": "Частичная оценка: вывод относится только к оценённым погрешностям.",
        "as_published": "В описании",
        "level_kind": "Уровень, вид",
        "value_at": "Значение ({level})",
        "times_tolerance": "× допуск",
        "not_stated": "не указано",
        "exceeding_title": "Превышает согласованный допуск",
        "not_assessed_title": "Не оценено (на них вместе остаётся {left}′ бюджета)",
        "not_assessed_none_left": "Не оценено (оценённые погрешности уже исчерпали весь бюджет)",
        "exceeding_legend": "выделено: × допуск > 1",
        "warnings": "Предупреждения",
    },
    "uk": {
        "compare_title": "Порівняння датчиків за технічними описами",
        "unit_s": "с",
        "compare_summary": "Вимогу задовольняють {met} з {total} кандидатів.",
        "compare_summary_partial": "Вимогу за всіма похибками задовольняють {met} з {total} кандидатів; ще {partial} — лише за похибками, вказаними в їхніх паспортах (частково).",
        "compare_best": "Найкращий: {name}.",
        "compare_level_note": "Кожне значення з опису перед додаванням зводиться до рівня {level}; "
                              "ΔA — похибка азимута першого порядку від кожної похибки окремо.",
        "balanced_tolerances": "Узгоджені допуски",
        "scenarios": "Варіанти умов",
        "scenarios_note": "Кожного кандидата оцінюють за найгіршим варіантом.",
        "ranking": "Ранжування за запасом",
        "candidate": "Кандидат",
        "grade_technology": "Клас, технологія",
        "total_col": "ΔA, ′ ({level}, {combine})",
        "margin_col": "Запас, ′",
        "dominant_term": "Основна похибка",
        "ready_after_col": "Час готовності",
        "not_assessed_col": "Не оцінено",
        "n_of_m": "{n} з {m}",
        "partial_headline": "частково: {n} з {m} похибок не вказано",
        "not_met_plain": "не виконано",
        "partial": "частково",
        "never": "ніколи",
        "ranking_note": "«Час готовності» — найменший час осереднення, за якого кандидат задовольняє "
                        "вимогу за оціненими похибками («ніколи» — неусереднювані похибки "
                        "перевищують її за будь-якого часу до 10⁷ с). «Частково» — опис задає не всі "
                        "похибки: висновок стосується лише оцінених, ΔA — оцінка знизу.",
        "plot_compare": "Сумарна ΔA кожного кандидата ({level}, {combine}, логарифмічна шкала) та "
                        "вимога; «≥» — часткова оцінка, оцінка знизу",
        "plot_requirement": "вимога {target}′",
        "sources": "Джерела",
        "group_gyro": "гіроскопи",
        "group_accel": "акселерометри",
        "group_gyro_title": "Гіроскопи",
        "group_accel_title": "Акселерометри",
        "values_read_from": "значення взято з",
        "datasheet_file": "Файл опису",
        "candidate_total": "Разом {rss}′ СКВ, {sum}′ арифметична сума",
        "binding_scenario_is": "визначальний варіант: {name}",
        "meets": "задовольняє",
        "does_not_meet": "не задовольняє",
        "the_requirement": "вимогу {target}′",
        "ready_after": "Готовність через {time} с ({minutes} хв).",
        "ready_never": "За жодного часу осереднення до 10⁷ с вимога не виконується.",
        "partial_note": "Часткова оцінка: висновок стосується лише оцінених похибок.",
        "as_published": "В описі",
        "level_kind": "Рівень, вид",
        "value_at": "Значення ({level})",
        "times_tolerance": "× допуск",
        "not_stated": "не вказано",
        "exceeding_title": "Перевищує узгоджений допуск",
        "not_assessed_title": "Не оцінено (на них разом лишається {left}′ бюджету)",
        "not_assessed_none_left": "Не оцінено (оцінені похибки вже вичерпали весь бюджет)",
        "exceeding_legend": "виділено: × допуск > 1",
        "warnings": "Попередження",
    },
}
for _lang, _entries in _COMPARE_MESSAGES.items():
    _MESSAGES[_lang].update(_entries)


_REVIEW_MESSAGES: dict[str, dict[str, str]] = {
    # Names of the values a document holds (enumerations), the sensor technology labels, the
    # simulation and sweep pages, and the sentences the program writes into a document in
    # English (remarks, warnings, reasons: translated by :meth:`Translator.text`). Merged into
    # _MESSAGES.
    "en": {
        "combine_rss": "RSS",
        "combine_sum": "SUM",
        "method_exact": "exact",
        "method_clarabel": "clarabel",
        "objective_balanced": "balanced",
        "objective_reciprocal-cost": "reciprocal-cost",
        "statistic_sigma": "sigma",
        "statistic_bound": "bound",
        "level_bound": "bound",
        "published_max": "max",
        "published_typ": "typ",
        "published_unstated": "unstated",
        "grade_navigation": "navigation",
        "grade_tactical": "tactical",
        "grade_industrial": "industrial",
        "grade_consumer": "consumer",
        "kind_imu": "imu",
        "kind_gyro": "gyro",
        "kind_accelerometer": "accelerometer",
        "tech_RLG": "RLG",
        "tech_FOG": "FOG",
        "tech_MEMS": "MEMS",
        "tech_HRG": "HRG",
        "tech_DTG": "DTG",
        "tech_quartz": "quartz",
        "tech_other": "other",
        "conv_repeatability": "repeatability",
        "conv_unqualified": "unqualified",
        "conv_allan_minimum": "allan_minimum",
        "conv_ieee_b": "ieee_b",
        "conv_average_std": "average_std",
        "conv_angle_random_walk": "angle_random_walk",
        "conv_density_two_sided": "density_two_sided",
        "conv_density_one_sided": "density_one_sided",
        "conv_pulse_value": "pulse_value",
        "conv_allan_q": "allan_q",
        "verdict_met": "met",
        "verdict_not_met": "not met",
        "verdict_impossible": "impossible",
        "verdict_not_assessed": "not assessed",
        "verdict_met (partial)": "met (partial)",
        "verdict_not_met (partial)": "not met (partial)",
        "verdict_undecided": "undecided",
        "scenario_base": "base",
        "scen_latitude": "latitude",
        "scen_gravity": "gravity",
        "scen_time": "time",
        "scen_max_tilt": "max_tilt",
        "scen_heading": "heading",
        "scen_configuration": "configuration",
        "scen_algorithm": "algorithm",
        "scen_positions": "positions",
        "scen_index_time": "index_time",
        "scen_index_axis": "index_axis",
        "scen_same": "same as the spec",
        "gravity_given": "given",
        "heading_worst_value": "worst",
        "group_gyros_rlg": "Laser gyros (LG)",
        "group_accels_rlg": "Accelerometers (AC)",
        "group_gyros_tech": "Gyros ({tech})",
        "group_accels_tech": "Accelerometers ({tech})",
        "group_gyros_plain": "Gyros",
        "group_accels_plain": "Accelerometers",
        "group_indexing": "Turntable",
        "config_three": "three-axis",
        "config_single": "single-axis",
        "config_sensors": "{axes}: {gyros} + {accels}",
        "three_gyros": "three gyros",
        "three_accels": "three accelerometers",
        "one_gyro": "one gyro",
        "one_accel": "one accelerometer",
        "sensors_tech": "{sensors} ({tech})",
        "symbol_gyro": "gyro {symbol}",
        "symbol_accel": "accel {symbol}",
        "symbol_indexing": "indexing {symbol}",
        "sweep_title": "ΔA over {field}",
        "field_site.latitude": "site.latitude",
        "field_alignment.time": "alignment.time",
        "field_alignment.max_tilt": "alignment.max_tilt",
        "field_alignment.heading": "alignment.heading",
        "diff_rss": "RSS",
        "id_col": "Id",
        # simulate
        "sim_title": "time-domain simulation",
        "sim_operating_point": "Operating point",
        "sim_latitude": "Latitude φ",
        "sim_time": "alignment (averaging) time T",
        "sim_turns_included": "turns included",
        "sim_tilt": "tilt ±{tilt} (pitch and roll signs drawn per run)",
        "sim_heading_worst": "heading worst, simulated at A = {heading}",
        "sim_heading": "heading ψ = {heading}",
        "sim_simulation": "Simulation",
        "sim_runs_line": "{runs} runs, seed {seed}, {rate} ({samples} samples per run and channel)",
        "sim_method": "Each run draws the errors given (normal at 1σ, or uniform for a bound), integrates the true Earth rate and specific force with them, quantises the cumulative angle and velocity with the pulse values from a random initial phase, {rest}.",
        "sim_turn_axis_case": "the case z axis",
        "sim_turn_axis_levelled": "the local vertical (levelled table)",
        "sim_method_turns": "turns the unit about {axis} between dwells to the commanded angles (plus the indexing angle error of each stop), discards the samples of each turn while the drifts and bias walks run on, averages the increments of each dwell ({dwell}, its counter starting at a random phase), demodulates the dwells with the commanded angles and runs the procedure's alignment algorithm",
        "sim_method_one": "averages the increments over T and runs the alignment algorithm",
        "sim_azimuth_error": "Azimuth error",
        "sim_mean": "Mean, ′",
        "sim_max": "max",
        "sim_simulated": "Simulated",
        "sim_expectation": "Strict expectation for these draws",
        "sim_analytic_rss": "Analytic, model {model}, RSS",
        "sim_analytic_sum": "Analytic, model {model}, linear sum",
        "sim_expectation_note": "The strict expectation is the first-order model with independent per-axis draws (RSS over the axes, the linear drift's mean ½, quantisation 1/√6 per axis), averaged over the tilt sign cases the runs meet; the {model} model's figures are the report's (worst-case sign combination over the axes), at 1σ.",
        "sim_requirement_at_confidence": "at {p} (two-sided)",
        "sim_requirement_at_sigma": "at {sigma}σ",
        "sim_simulated_quantile": "Simulated {p} quantile of |ΔA|",
        "sim_simulated_sigma": "Simulated {sigma}σ (RMS × {sigma})",
        "sim_interval": "95 % interval [{low}, {high}] from {runs} runs",
        "sim_interval_method_bootstrap_t": "The 95 % intervals of the RMS are bootstrap-t intervals over the runs (the log of the mean square, studentised by the sample m₄/m₂²); they do not assume Gaussian errors.",
        "sim_interval_method_bootstrap_t_or_chi2": "The 95 % intervals of the RMS are bootstrap-t intervals over the runs (the log of the mean square, studentised by the sample m₄/m₂²); they do not assume Gaussian errors. With so few runs each is widened to at least the χ² interval of Gaussian errors.",
        "sim_verdict_met": "met",
        "sim_verdict_not_met": "NOT met",
        "sim_verdict_undecided": "undecided",
        "sim_why_met": "the whole interval is within the requirement",
        "sim_why_not_met": "the whole interval exceeds the requirement",
        "sim_why_undecided": "the interval contains the requirement; about {runs} runs would decide it",
        "sim_per_term": "Per term",
        "sim_per_term_note": "One error at a time (all others zero), same seeds. Simulated: RMS of ΔA over the runs; expected: the strict expectation (quantisation with the end phase the true rate fixes); analytic: the {model} model, 1σ.",
        "sim_col_simulated_rms": "Simulated RMS, ′ (95 % interval)",
        "sim_col_expected": "Expected, ′",
        "sim_col_sigma": "Analytic σ reading, ′",
        "sim_col_bound": "Analytic bound, ′",
        "sim_col_ratio_sigma": "Simulated/σ reading",
        "sim_col_ratio_bound": "Simulated/bound",
        "sim_analytic_note": "Analytic contributions ({model}, 1σ); run with `--per-term` to simulate each error alone.",
        "sim_col_analytic": "Analytic, ′",
        "sim_col_analytic_1s": "Analytic, ′ (1σ)",
        "sim_col_simulated": "Simulated, ′",
        "sim_histogram_alt": "Histogram of the simulated azimuth error",
        "sim_histogram_alt_ns": "Histogram of the simulated azimuth error and A(t) of the noise study",
        "sim_runs": "Runs",
        "sim_runs_value": "{runs} (seed {seed}), {rate}, {samples} samples per run and channel",
        "sim_signs": "signs drawn per run",
        "sim_heading_worst_at": "worst, simulated at A = {heading}",
        "sim_turns_detail": "simulated: {dwell} averaged per dwell, the samples of each turn discarded, the dwells demodulated with the commanded angles",
        "sim_requirement_line": "ΔA ≤ {target} at {sigma}σ; simulated {simulated}",
        "sim_histogram_caption": "Simulated azimuth errors of {runs} runs with the analytic ±1σ/±3σ marks.",
        "sim_noise_caption": "A(t) of one record for the five processing methods, with the ±target band.",
        "sim_plot_runs": "runs",
        "sim_plot_error": "azimuth error, ′",
        "sim_plot_strict": "strict expectation",
        "sim_plot_model_rss": "{model} RSS",
        "sim_plot_time": "time, s",
        "sim_plot_a": "A(t) − A, ′",
        "model_name_paper": "paper",
        "model_name_strict": "strict",
        "sim_plot_simulated": "simulated, {runs} runs",
        "sim_plot_title": "{name}: azimuth error",
        "plot_group_gyro": "gyro",
        "plot_group_accel": "accel",
        "plot_group_indexing": "indexing",
        "ns_title": "LG noise study",
        "ns_title_paper": "LG noise study (the paper's «Погрешности ЛГ – случайные функции времени»)",
        "ns_setup": "A level unit, {rate} LG output with read-out noise of amplitude (3σ) {amplitude} per sample, pulse μ = {pulse}, in-run bias drifting to {bias} over the {duration} record; {records} records. Each method estimates the rate at every second from the data on [0, t]. δA = 3σ of A(t) across records and mean A (error from the true heading) at t = {at}; readiness = the time after which δA stays ≤ {target}. Smoothing: moving average of {samples} samples ({smoothing}); clipping: {clip} readings replaced by the mean.",
        "ns_setup_short": "{rate} LG output, read-out noise amplitude (3σ) {amplitude} per sample; {records} records; δA = 3σ of A(t) across records at t = {at}; readiness: δA stays ≤ {target}.",
        "ns_scenario_head": "R = {rw}; read-out σ = {readout}, measured output amplitude {amplitude}",
        "ns_method": "Method",
        "ns_delta_at": "δA at {t}, ′",
        "ns_mean_a": "Mean A, ′",
        "ns_readiness": "Readiness, s",
        "ns_not_reached": "not reached",
        "ns_gain": "Raw against smoothing + averaging: δA ratio {gain}",
        "ns_gain_time": ", readiness-time ratio {gain}",
        "ns_paper_head": "Against the paper.",
        "ns_paper": "The paper reports δA = {raw} → {smoothed} ({ratio}×) with the mean kept ({raw_mean} → {smoothed_mean}) and a readiness time cut by an order of magnitude; no gain from decimation; clipping lowering δA to {clipped} but moving the mean to {clipped_mean}; the least-squares fit leaving δA ({ls}) and moving the mean ({ls_mean}). Why the simulation comes out as it does:",
        "ns_why_integrates": "An LG integrates: its output is a pulse count, so the average of the increments over [0, t] is the count difference over t. A white read-out (angle) noise therefore enters the raw average only through its two end points, as √2·σ/t; a white *rate* noise (random walk R) as R/√t.",
        "ns_why_decimation": "**Decimation** (reading the counter at 1 Hz) keeps the end points, hence changes nothing: identical to raw here, \"practically no result\" in the paper.",
        "ns_why_smoothing": "**Smoothing + moving average** weights the increments by a trapezoid: the read-out noise at each end is averaged over M samples, its contribution falls by up to √M = {gain} (less where the quantisation of a nearly constant angle is not white), and a linear filter keeps the mean. It cannot reduce a white rate noise, for which the plain mean is already optimal: where the random walk dominates, smoothing gains nothing. The paper's {ratio}× and \"order of magnitude\" fit a read-out-dominated LG; its smoothing length, averaging window, latitude and the split of its noise into read-out and random walk are not stated, so only the trend, not the figures, can be reproduced.",
        "ns_why_clipping": "**Clipping** single readings breaks the pairs of opposite increments a read-out noise makes (a reading high because the angle read high is followed by one low): each replaced reading leaves half a pair in the sum, so the error grows instead of falling. The paper's lower δA after clipping is not reproduced with a read-out noise; a mean shift is.",
        "ns_why_least_squares": "**The least-squares line** evaluated at the current time weights the end samples most: the noise does not fall (it grows about 2×) and a drifting bias is extrapolated, moving the mean, as in the paper.",
        "ns_paper_short": "The paper: δA {raw} → {smoothed} with smoothing + averaging, readiness time cut by an order of magnitude.",
        "s_ns_raw": "raw averaging",
        "s_ns_decimated": "decimation {num} Hz → 1 Hz",
        "s_ns_clipped": "clipping the tails",
        "s_ns_least_squares": "linear least-squares fit",
        "s_ns_smoothed": "smoothing + moving average",
        # sentences the program writes into documents (matched by Translator.text)
        "s_not_given": "{id} was not given: counted as zero.",
        "s_partial_headline": "Partial: {num} of {num2} terms have no value from a datasheet or the spec and count as zero, so the verdict does not cover them: {ids}.",
        "s_given_at": "{id} was given at {level}; converted to {level2}.",
        "s_characteristic": "{id} is a characteristic, simulated as written ({num} {unit}), not as a {level} value.",
        "s_heading_worst": "Heading 'worst' is simulated at A = 45° (ψ' = 45°).",
        "s_turned": "The unit is turned between dwells ({procedure}): one record of {num} s from turn-on, {num2} s averaged per dwell, the samples of each turn discarded, the dwells demodulated with the commanded angles.",
        "s_in_run_law": "The in-run bias is simulated by its law '{law}' (w = {num}), not at the model's in_run_weight {num2}.",
        "s_procedure_one": "1 position",
        "s_procedure_many": "{num} positions ({angles})",
        "s_procedure_many_turn": "{num} positions ({angles}), {num2} s per turn",
        "s_against": "{name} against {name2}",
        "s_sensor_values": "Sensor values from the datasheet {file} ({name}).",
        "s_sensor_values_plain": "Sensor values from the datasheet {file}.",
        "s_sensor_values_two": "Gyro values from the datasheet {file} ({name}); accelerometer values from the datasheet {file2} ({name2}).",
        "s_gravity_normal": "WGS-84 normal gravity (Somigliana, ellipsoid surface)",
        "s_paper_one_position": "form: paper models one position",
        "s_first_order": "first order does not hold: {text}",
        "s_first_order_term": "{id} (exact/first order {num})",
        "s_first_order_total": "the worst-sign total {num}° exceeds 5°",
        "s_first_order_ratio": "the worst-sign total (exact/first order {num})",
        "s_first_order_population": "the population RMS (exact/first order {num})",
        "s_first_order_population_plain": "the population RMS",
        "s_impossible_term": "gyrocompassing impossible: {id} = {num} {unit} gives a horizontal-rate error of {num2} °/h ≥ horizontal Earth rate {num3} °/h at {num4}°",
        "s_impossible_term_plain": "gyrocompassing impossible: {id} gives a horizontal-rate error of {num2} °/h ≥ horizontal Earth rate {num3} °/h at {num4}°",
        "s_impossible_total": "gyrocompassing impossible: the errors together give a horizontal-rate error of {num2} °/h ≥ horizontal Earth rate {num3} °/h at {num4}°",
        "s_impossible_fraction": "gyrocompassing impossible for {num} % of the units: their horizontal-rate error leaves the azimuth undetermined (horizontal Earth rate {num2} °/h at {num3}°; the limit is {num4} %)",
        "s_ceilings": "The ceilings of {ids} bind: with every free term at its ceiling the allocation's total is {num}′, so the target {num2}′ is met with a margin of {num3}′.",
        "s_held_zero": "{id} is neither free nor given: it is held at zero in the allocation.",
        "s_range_requirement": "Requirement {form} over latitudes {num}° to {num2}°: the tolerances hold at every latitude of the range ({num3} grid latitudes as constraints, checked on a 0.1° grid around the largest: worst total/requirement {num4}); the allocation binds at φ = {num5}°.",
        "s_range_shown_closest": "The budget is shown at φ = {num}°, where the spec's sensors come closest to the requirement (requirement there {num2}′).",
        "s_range_shown_binding": "The budget is shown at the binding latitude φ = {num}° (requirement there {num2}′).",
        "s_sec_form": "{num}′ · sec φ",
        "s_tolerances_method": "the spec's {objective} allocation ({method} path, {num} scenario)",
        "s_tolerances_method_many": "the spec's {objective} allocation ({method} path, {num} scenarios)",
        "s_published_as": "{ids}: published as '{level}', read as {level2} (the datasheet's sigma_map).",
        "s_no_gyro_terms": "No gyro terms: the candidate's datasheet has no gyros; combine it with another datasheet (--gyro GYRO.yaml --accel ACCEL.yaml).",
        "s_no_accel_terms": "No accelerometer terms: the candidate's datasheet has no accelerometers; combine it with another datasheet (--gyro GYRO.yaml --accel ACCEL.yaml).",
        "s_not_assessed_left": "{num} term(s) not assessed; the verdict holds for the assessed terms only, which leave {num2}′ of the budget for them together.",
        "s_not_assessed_none": "{num} term(s) not assessed; the assessed terms already use the whole budget.",
        "s_given_as": "{id}: given as {kind} × {num} ({text}).",
        "s_given_as_plain": "{id}: given as {kind} ({text}).",
        "s_converted": "{id}: converted from {level} to {level2} (× {num}).",
        "s_converted_plain": "{id}: converted from {level} to {level2}.",
        "s_band": "{id}: a density measured in {num}–{num2} Hz, taken as white noise; it is not the Allan random-walk coefficient.",
        "s_as_stated": "{id}: as stated: {data}.",
        "s_assumption": "{id}: assumption: {data}.",
        "s_not_stated": "{id} not stated: not assessed.",
        "s_no_gyro_sheet": "{id}: no gyro datasheet.",
        "s_no_accel_sheet": "{id}: no accelerometer datasheet.",
        "s_in_run_not_repeatability": "The in-run bias stability the datasheet gives is not run-to-run repeatability.",
        "s_balanced_tolerance": "Balanced tolerance {qty}.",
        "s_balanced_tolerance_alone": "Balanced tolerance {qty}; alone it could take at most {qty2}.",
        "s_density_check": "{file}: other: '{name}' ({data}) is {num}× the angle random walk as a two-sided density and {num2}× as a one-sided one: more than 10 % apart either way",
        "s_noise_with_rw": "with the spec's random walk",
        "s_noise_readout": "read-out noise only",
        "conv_meaning_repeatability": "run-to-run (turn-on to turn-on) bias repeatability: the model's term itself",
        "conv_meaning_unqualified": "a bias figure the datasheet does not qualify as run-to-run or in-run; assessed as the run-to-run bias, the term static gyrocompassing is most sensitive to (stated as an assumption in the comparison)",
        "conv_meaning_allan_minimum": "minimum of the Allan deviation curve (most datasheets' 'bias instability'); B = σ_min / 0.6643 = 1.505 σ_min",
        "conv_meaning_ieee_b": "the IEEE Std 952 bias-instability coefficient B itself",
        "conv_meaning_average_std": "standard deviation of τ-second averages over a run (tau required); taken as the 1σ in-run bias change δω directly",
        "conv_meaning_angle_random_walk": "angle-random-walk coefficient N (e.g. deg/√h; the Allan deviation's −½ slope read at τ = 1 in the unit's time): the model's term itself",
        "conv_meaning_density_two_sided": "two-sided white rate-noise density (e.g. deg/s/√Hz): equal to N",
        "conv_meaning_density_one_sided": "one-sided rate-noise density (a spectrum analyser's): × 1/√2 to N",
        "conv_meaning_pulse_value": "the weight of one output pulse (angle or velocity increment): the model's term itself",
        "conv_meaning_allan_q": "the Allan quantisation-noise coefficient Q (σ = √3·Q/τ, IEEE Std 952 Annex C) of a pulse output: μ = √12·Q = 3.464 Q (assumes the noise is the pulse rounding, uniform over one pulse)",
    },
    "ru": {
        "combine_rss": "СКО",
        "combine_sum": "сумма",
        "method_exact": "точное (в замкнутой форме)",
        "method_clarabel": "численное (Clarabel)",
        "objective_balanced": "сбалансированный",
        "objective_reciprocal-cost": "обратная стоимость",
        "statistic_sigma": "по СКО",
        "statistic_bound": "граница",
        "level_bound": "граница",
        "published_max": "макс.",
        "published_typ": "тип.",
        "published_unstated": "уровень не указан",
        "grade_navigation": "навигационный",
        "grade_tactical": "тактический",
        "grade_industrial": "промышленный",
        "grade_consumer": "бытовой",
        "kind_imu": "инерциальный блок",
        "kind_gyro": "гироскоп",
        "kind_accelerometer": "акселерометр",
        "tech_RLG": "ЛГ",
        "tech_FOG": "ВОГ",
        "tech_MEMS": "МЭМС",
        "tech_HRG": "ВТГ",
        "tech_DTG": "ДНГ",
        "tech_quartz": "кварцевые",
        "tech_other": "другая",
        "conv_repeatability": "невоспроизводимость",
        "conv_unqualified": "без уточнения",
        "conv_allan_minimum": "минимум девиации Аллана",
        "conv_ieee_b": "коэффициент B (IEEE 952)",
        "conv_average_std": "СКО средних за τ",
        "conv_angle_random_walk": "коэффициент случайного ухода",
        "conv_density_two_sided": "двусторонняя плотность шума",
        "conv_density_one_sided": "односторонняя плотность шума",
        "conv_pulse_value": "цена импульса",
        "conv_allan_q": "коэффициент Q Аллана",
        "verdict_met": "выполнено",
        "verdict_not_met": "не выполнено",
        "verdict_impossible": "невозможно",
        "verdict_not_assessed": "не оценено",
        "verdict_met (partial)": "выполнено (частично)",
        "verdict_not_met (partial)": "не выполнено (частично)",
        "verdict_undecided": "не решено",
        "scenario_base": "основной",
        "scen_latitude": "широта",
        "scen_gravity": "сила тяжести",
        "scen_time": "время",
        "scen_max_tilt": "наклон",
        "scen_heading": "курс",
        "scen_configuration": "состав",
        "scen_algorithm": "алгоритм",
        "scen_positions": "положения",
        "scen_index_time": "время поворота",
        "scen_index_axis": "ось поворота",
        "scen_same": "как в ТЗ",
        "gravity_given": "задано",
        "heading_worst_value": "наихудший",
        "group_gyros_rlg": "Лазерные гироскопы (ЛГ)",
        "group_accels_rlg": "Акселерометры (АК)",
        "group_gyros_tech": "Гироскопы ({tech})",
        "group_accels_tech": "Акселерометры ({tech})",
        "group_gyros_plain": "Гироскопы",
        "group_accels_plain": "Акселерометры",
        "group_indexing": "Поворотное устройство",
        "config_three": "трёхосный",
        "config_single": "одноосный",
        "config_sensors": "{axes}: {gyros} + {accels}",
        "three_gyros": "три гироскопа",
        "three_accels": "три акселерометра",
        "one_gyro": "один гироскоп",
        "one_accel": "один акселерометр",
        "sensors_tech": "{sensors} ({tech})",
        "symbol_gyro": "гироскоп {symbol}",
        "symbol_accel": "акселерометр {symbol}",
        "symbol_indexing": "поворот {symbol}",
        "sweep_title": "ΔA в зависимости от параметра {field}",
        "field_site.latitude": "«широта»",
        "field_alignment.time": "«время выставки»",
        "field_alignment.max_tilt": "«наклон»",
        "field_alignment.heading": "«курс»",
        "diff_rss": "СКО",
        "id_col": "Код",
        "sim_title": "моделирование во временной области",
        "sim_operating_point": "Условия",
        "sim_latitude": "Широта φ",
        "sim_time": "время осреднения T",
        "sim_turns_included": "включая повороты",
        "sim_tilt": "наклон ±{tilt} (знаки тангажа и крена разыгрываются в каждом опыте)",
        "sim_heading_worst": "курс наихудший, моделируется при A = {heading}",
        "sim_heading": "курс ψ = {heading}",
        "sim_simulation": "Моделирование",
        "sim_runs_line": "опытов: {runs}, начальное число {seed}, {rate} ({samples} отсчётов на опыт и канал)",
        "sim_method": "В каждом опыте разыгрываются заданные погрешности (нормально на уровне 1σ или равномерно для границы), с ними интегрируются истинная угловая скорость Земли и кажущееся ускорение, накопленные угол и скорость квантуются ценами импульсов со случайной начальной фазой, {rest}.",
        "sim_turn_axis_case": "оси z корпуса",
        "sim_turn_axis_levelled": "местной вертикали (горизонтированный стол)",
        "sim_method_turns": "блок поворачивается вокруг {axis} между положениями на заданные углы (с погрешностью угла каждой остановки), отсчёты во время поворота отбрасываются, а дрейфы и блуждания смещений продолжаются, приращения в каждом положении осредняются ({dwell}, счётчик начинается со случайной фазы), положения демодулируются заданными углами и выполняется алгоритм выставки процедуры",
        "sim_method_one": "приращения осредняются за T и выполняется алгоритм выставки",
        "sim_azimuth_error": "Ошибка азимута",
        "sim_mean": "Среднее, ′",
        "sim_max": "макс.",
        "sim_simulated": "Моделирование",
        "sim_expectation": "Ожидание по строгой модели для этих розыгрышей",
        "sim_analytic_rss": "Аналитически, модель {model}, СКО",
        "sim_analytic_sum": "Аналитически, модель {model}, арифметическая сумма",
        "sim_expectation_note": "Ожидание по строгой модели — модель первого порядка с независимыми розыгрышами по осям (СКО по осям, среднее линейного дрейфа ½, квантование 1/√6 по оси), осреднённая по встретившимся в опытах сочетаниям знаков наклона; значения модели {model} — значения отчёта (наихудшее сочетание знаков по осям), уровень 1σ.",
        "sim_requirement_at_confidence": "с доверительной вероятностью {p} (двусторонней)",
        "sim_requirement_at_sigma": "на уровне {sigma}σ",
        "sim_simulated_quantile": "Моделированная квантиль {p} для |ΔA|",
        "sim_simulated_sigma": "Моделированное значение {sigma}σ (СКЗ × {sigma})",
        "sim_interval": "95-процентный интервал [{low}, {high}] по {runs} опытам",
        "sim_interval_method_bootstrap_t": "95-процентные интервалы СКЗ построены бутстрепом-t по опытам (логарифм среднего квадрата, нормированный по выборочному m₄/m₂²) и не предполагают гауссовых ошибок.",
        "sim_interval_method_bootstrap_t_or_chi2": "95-процентные интервалы СКЗ построены бутстрепом-t по опытам (логарифм среднего квадрата, нормированный по выборочному m₄/m₂²) и не предполагают гауссовых ошибок. При столь малом числе опытов каждый расширен не менее чем до интервала χ² для гауссовых ошибок.",
        "sim_verdict_met": "выполнено",
        "sim_verdict_not_met": "НЕ выполнено",
        "sim_verdict_undecided": "не решено",
        "sim_why_met": "весь интервал в пределах требования",
        "sim_why_not_met": "весь интервал превышает требование",
        "sim_why_undecided": "интервал содержит требование; решат примерно {runs} опытов",
        "sim_per_term": "По составляющим",
        "sim_per_term_note": "По одной погрешности (остальные нулевые), те же начальные числа. Моделирование: СКЗ ΔA по опытам; ожидание: по строгой модели (квантование с конечной фазой, которую задаёт истинная скорость); аналитически: модель {model}, 1σ.",
        "sim_col_simulated_rms": "СКЗ моделирования, ′ (95-процентный интервал)",
        "sim_col_expected": "Ожидание, ′",
        "sim_col_sigma": "Аналитически, по СКО, ′",
        "sim_col_bound": "Аналитически, граница, ′",
        "sim_col_ratio_sigma": "Моделирование / по СКО",
        "sim_col_ratio_bound": "Моделирование / граница",
        "sim_analytic_note": "Аналитические вклады ({model}, 1σ); чтобы моделировать каждую погрешность отдельно, запустите с `--per-term`.",
        "sim_col_analytic": "Аналитически, ′",
        "sim_col_analytic_1s": "Аналитически, ′ (1σ)",
        "sim_col_simulated": "Моделирование, ′",
        "sim_histogram_alt": "Гистограмма моделированной ошибки азимута",
        "sim_histogram_alt_ns": "Гистограмма моделированной ошибки азимута и A(t) исследования шума",
        "sim_runs": "Опыты",
        "sim_runs_value": "{runs} (начальное число {seed}), {rate}, {samples} отсчётов на опыт и канал",
        "sim_signs": "знаки разыгрываются в каждом опыте",
        "sim_heading_worst_at": "наихудший, моделируется при A = {heading}",
        "sim_turns_detail": "моделирование: осреднение {dwell} в каждом положении, отсчёты поворотов отбрасываются, положения демодулируются заданными углами",
        "sim_requirement_line": "ΔA ≤ {target} на уровне {sigma}σ; моделирование {simulated}",
        "sim_histogram_caption": "Моделированные ошибки азимута в {runs} опытах с аналитическими отметками ±1σ/±3σ.",
        "sim_noise_caption": "A(t) одной записи для пяти способов обработки и полоса ±требование.",
        "sim_plot_runs": "опыты",
        "sim_plot_error": "ошибка азимута, угл. мин",
        "sim_plot_strict": "ожидание по строгой модели",
        "sim_plot_model_rss": "{model}, СКО",
        "sim_plot_time": "время t, с",
        "sim_plot_a": "A(t) − A, угл. мин",
        "model_name_paper": "модель статьи",
        "model_name_strict": "строгая модель",
        "sim_plot_simulated": "моделирование, опытов: {runs}",
        "sim_plot_title": "{name}: ошибка азимута",
        "plot_group_gyro": "гироскоп",
        "plot_group_accel": "акселерометр",
        "plot_group_indexing": "поворот",
        "ns_title": "Исследование шума ЛГ",
        "ns_title_paper": "Исследование шума ЛГ (раздел статьи «Погрешности ЛГ – случайные функции времени»)",
        "ns_setup": "Блок в горизонте, выход ЛГ {rate} с шумом съёма амплитуды (3σ) {amplitude} на отсчёт, цена импульса μ = {pulse}, смещение нуля в запуске дрейфует до {bias} за запись {duration}; записей: {records}. Каждый способ оценивает скорость в каждую секунду по данным на [0, t]. δA = 3σ A(t) по записям и среднее A (ошибка относительно истинного курса) при t = {at}; время готовности — время, после которого δA остаётся ≤ {target}. Сглаживание: скользящее среднее по {samples} отсчётам ({smoothing}); отсечение: {clip} отсчётов заменяются средним.",
        "ns_setup_short": "Выход ЛГ {rate}, амплитуда шума съёма (3σ) {amplitude} на отсчёт; записей: {records}; δA = 3σ A(t) по записям при t = {at}; готовность: δA остаётся ≤ {target}.",
        "ns_scenario_head": "R = {rw}; σ шума съёма = {readout}, измеренная амплитуда выхода {amplitude}",
        "ns_method": "Способ",
        "ns_delta_at": "δA при {t}, ′",
        "ns_mean_a": "Среднее A, ′",
        "ns_readiness": "Готовность, с",
        "ns_not_reached": "не достигнута",
        "ns_gain": "Без обработки против сглаживания с осреднением: отношение δA {gain}",
        "ns_gain_time": ", отношение времени готовности {gain}",
        "ns_paper_head": "Сравнение со статьёй.",
        "ns_paper": "В статье δA = {raw} → {smoothed} ({ratio}×) при сохранении среднего ({raw_mean} → {smoothed_mean}) и сокращении времени готовности на порядок; прореживание не даёт выигрыша; отсечение снижает δA до {clipped}, но смещает среднее до {clipped_mean}; метод наименьших квадратов оставляет δA ({ls}) и смещает среднее ({ls_mean}). Почему моделирование даёт такой результат:",
        "ns_why_integrates": "ЛГ интегрирует: его выход — счёт импульсов, поэтому среднее приращений на [0, t] — разность счёта, делённая на t. Белый шум съёма (по углу) входит в простое среднее лишь через две крайние точки, как √2·σ/t; белый шум *скорости* (случайный уход R) — как R/√t.",
        "ns_why_decimation": "**Прореживание** (чтение счётчика с частотой 1 Гц) сохраняет крайние точки и потому ничего не меняет: здесь совпадает с обработкой без изменений, в статье — «практически не даёт результата».",
        "ns_why_smoothing": "**Сглаживание со скользящим средним** взвешивает приращения трапецией: шум съёма на каждом конце осредняется по M отсчётам, его вклад падает вплоть до √M = {gain} раз (меньше, где квантование почти постоянного угла не белое), а линейный фильтр сохраняет среднее. Белый шум скорости он уменьшить не может — для него простое среднее уже оптимально: где преобладает случайный уход, сглаживание ничего не даёт. {ratio}× и «на порядок» в статье соответствуют ЛГ с преобладающим шумом съёма; длина сглаживания, окно осреднения, широта и разделение шума на шум съёма и случайный уход в статье не указаны, поэтому воспроизводится лишь тенденция, а не значения.",
        "ns_why_clipping": "**Отсечение** отдельных отсчётов разрывает пары противоположных приращений, которые создаёт шум съёма (завышенный отсчёт сменяется заниженным): каждый заменённый отсчёт оставляет в сумме половину пары, и ошибка растёт, а не падает. Меньшая δA после отсечения в статье с шумом съёма не воспроизводится; смещение среднего — воспроизводится.",
        "ns_why_least_squares": "**Прямая метода наименьших квадратов**, взятая в текущий момент, сильнее всего взвешивает крайние отсчёты: шум не падает (растёт примерно в 2 раза), а дрейфующее смещение экстраполируется и смещает среднее, как в статье.",
        "ns_paper_short": "В статье: δA {raw} → {smoothed} при сглаживании с осреднением, время готовности сокращается на порядок.",
        "s_ns_raw": "простое осреднение",
        "s_ns_decimated": "прореживание {num} Гц → 1 Гц",
        "s_ns_clipped": "отсечение выбросов",
        "s_ns_least_squares": "линейный метод наименьших квадратов",
        "s_ns_smoothed": "сглаживание + скользящее среднее",
        "s_not_given": "`{id}` не задана: считается равной нулю.",
        "s_partial_headline": "Частичная оценка: для {num} из {num2} погрешностей нет значения ни в техническом описании, ни в ТЗ; они считаются равными нулю, и вывод их не охватывает: {ids}.",
        "s_given_at": "`{id}` задана на уровне {level}; приведена к уровню {level2}.",
        "s_characteristic": "`{id}` — характеристика, моделируется как задана ({num} {unit}), а не как значение уровня {level}.",
        "s_heading_worst": "Наихудший курс моделируется при A = 45° (ψ' = 45°).",
        "s_turned": "Блок поворачивается между положениями ({procedure}): одна запись длительностью {num} с от включения, осреднение {num2} с в каждом положении, отсчёты поворотов отбрасываются, положения демодулируются заданными углами.",
        "s_in_run_law": "Смещение нуля в запуске моделируется по закону `{law}` (w = {num}), а не с весом модели `in_run_weight` = {num2}.",
        "s_procedure_one": "одно положение",
        "s_procedure_many": "положений: {num} ({angles})",
        "s_procedure_many_turn": "положений: {num} ({angles}), {num2} с на поворот",
        "s_against": "{name} по ТЗ «{name2}»",
        "s_sensor_values": "Значения погрешностей датчиков из технического описания {file} ({name}).",
        "s_sensor_values_plain": "Значения погрешностей датчиков из технического описания {file}.",
        "s_sensor_values_two": "Значения погрешностей гироскопов из технического описания {file} ({name}); акселерометров — из технического описания {file2} ({name2}).",
        "s_gravity_normal": "нормальная сила тяжести WGS-84 (формула Сомильяны, на поверхности эллипсоида)",
        "s_paper_one_position": "форма `paper` описывает одно положение",
        "s_first_order": "первое приближение неприменимо: {text}",
        "s_first_order_term": "`{id}` (точно/первое приближение {num})",
        "s_first_order_total": "сумма наихудших знаков {num}° превышает 5°",
        "s_first_order_ratio": "сумма наихудших знаков (точно/первое приближение {num})",
        "s_first_order_population": "СКО по совокупности приборов (точно/первое приближение {num})",
        "s_first_order_population_plain": "СКО по совокупности приборов",
        "s_impossible_term": "гирокомпасирование невозможно: `{id}` = {num} {unit} даёт ошибку горизонтальной составляющей скорости {num2} °/ч ≥ горизонтальной составляющей скорости Земли {num3} °/ч на широте {num4}°",
        "s_impossible_term_plain": "гирокомпасирование невозможно: `{id}` даёт ошибку горизонтальной составляющей скорости {num2} °/ч ≥ горизонтальной составляющей скорости Земли {num3} °/ч на широте {num4}°",
        "s_impossible_total": "гирокомпасирование невозможно: погрешности вместе дают ошибку горизонтальной составляющей скорости {num2} °/ч ≥ горизонтальной составляющей скорости Земли {num3} °/ч на широте {num4}°",
        "s_impossible_fraction": "гирокомпасирование невозможно для {num} % приборов: ошибка горизонтальной составляющей скорости делает их азимут неопределённым (горизонтальная составляющая скорости Земли {num2} °/ч на широте {num3}°; предел {num4} %)",
        "s_ceilings": "Действуют верхние границы {ids}: когда все свободные погрешности на верхних границах, суммарная ошибка распределения {num}′, так что требование {num2}′ выполняется с запасом {num3}′.",
        "s_held_zero": "`{id}` не свободна и не задана: в распределении принимается равной нулю.",
        "s_range_requirement": "Требование {form} в диапазоне широт от {num}° до {num2}°: допуски выполняются на каждой широте диапазона ({num3} широт сетки как ограничения, проверка на сетке 0,1° вокруг наибольшей: наихудшее отношение итога к требованию {num4}); распределение определяется широтой φ = {num5}°.",
        "s_range_shown_closest": "Бюджет показан для φ = {num}°, где датчики ТЗ ближе всего к требованию (требование там {num2}′).",
        "s_range_shown_binding": "Бюджет показан для определяющей широты φ = {num}° (требование там {num2}′).",
        "s_sec_form": "{num}′ · sec φ",
        "s_tolerances_method": "сбалансированное распределение ТЗ (критерий {objective}, решение {method}, вариантов условий: {num})",
        "s_tolerances_method_many": "сбалансированное распределение ТЗ (критерий {objective}, решение {method}, вариантов условий: {num})",
        "s_published_as": "{ids}: в описании — «{level}», принято как {level2} (`sigma_map` описания).",
        "s_no_gyro_terms": "Нет погрешностей гироскопов: в описании кандидата нет гироскопов; объедините его с другим описанием (`--gyro GYRO.yaml --accel ACCEL.yaml`).",
        "s_no_accel_terms": "Нет погрешностей акселерометров: в описании кандидата нет акселерометров; объедините его с другим описанием (`--gyro GYRO.yaml --accel ACCEL.yaml`).",
        "s_not_assessed_left": "Не оценено погрешностей: {num}; вывод относится только к оценённым, которые оставляют на них вместе {num2}′ бюджета.",
        "s_not_assessed_none": "Не оценено погрешностей: {num}; оценённые погрешности уже исчерпали весь бюджет.",
        "s_given_as": "`{id}`: задана как «{kind}» × {num} ({text}).",
        "s_given_as_plain": "`{id}`: задана как «{kind}» ({text}).",
        "s_converted": "`{id}`: приведена к уровню {level2} (в описании — {level}; × {num}).",
        "s_converted_plain": "`{id}`: приведена к уровню {level2} (в описании — {level}).",
        "s_band": "`{id}`: плотность, измеренная в полосе {num}–{num2} Гц, принята за белый шум; это не коэффициент случайного ухода по Аллану.",
        "s_as_stated": "`{id}`: как указано в описании: «{data}».",
        "s_assumption": "`{id}`: допущение (из описания): «{data}».",
        "s_not_stated": "`{id}` не указана: не оценена.",
        "s_no_gyro_sheet": "`{id}`: нет описания гироскопов.",
        "s_no_accel_sheet": "`{id}`: нет описания акселерометров.",
        "s_in_run_not_repeatability": "Указанная в описании стабильность смещения нуля в запуске — не невоспроизводимость от запуска к запуску.",
        "s_balanced_tolerance": "Согласованный допуск {qty}.",
        "s_balanced_tolerance_alone": "Согласованный допуск {qty}; одна она могла бы составлять не более {qty2}.",
        "s_density_check": "{file}: в разделе `other` «{name}» ({data}) составляет {num}× коэффициента случайного ухода как двусторонняя плотность и {num2}× как односторонняя: расхождение более 10 % в обоих случаях",
        "s_noise_with_rw": "со случайным уходом из ТЗ",
        "s_noise_readout": "только шум съёма",
        "conv_meaning_repeatability": "невоспроизводимость смещения нуля от запуска к запуску: сама погрешность модели",
        "conv_meaning_unqualified": "значение смещения нуля, которое описание не относит ни к невоспроизводимости, ни к смещению в запуске; оценивается как невоспроизводимость — погрешность, к которой статическое гирокомпасирование наиболее чувствительно (указано в сравнении как допущение)",
        "conv_meaning_allan_minimum": "минимум кривой девиации Аллана («нестабильность смещения» большинства описаний); B = σ_мин / 0,6643 = 1,505 σ_мин",
        "conv_meaning_ieee_b": "сам коэффициент нестабильности смещения B по IEEE Std 952",
        "conv_meaning_average_std": "СКО средних за τ секунд в запуске (нужно указать `tau`); принимается непосредственно за изменение смещения в запуске δω на уровне 1σ",
        "conv_meaning_angle_random_walk": "коэффициент случайного ухода N (например, °/√ч; наклон −½ девиации Аллана при τ = 1 в единицах времени): сама погрешность модели",
        "conv_meaning_density_two_sided": "двусторонняя плотность белого шума скорости (например, °/с/√Гц): равна N",
        "conv_meaning_density_one_sided": "односторонняя плотность шума скорости (спектроанализатора): × 1/√2 к N",
        "conv_meaning_pulse_value": "вес одного выходного импульса (приращения угла или скорости): сама погрешность модели",
        "conv_meaning_allan_q": "коэффициент шума квантования Q по Аллану (σ = √3·Q/τ, IEEE Std 952, приложение C) импульсного выхода: μ = √12·Q = 3,464 Q (если шум — округление до импульса, равномерное в пределах импульса)",
    },
    "uk": {
        "combine_rss": "СКВ",
        "combine_sum": "сума",
        "method_exact": "точний (у замкненій формі)",
        "method_clarabel": "чисельний (Clarabel)",
        "objective_balanced": "збалансований",
        "objective_reciprocal-cost": "обернена вартість",
        "statistic_sigma": "за СКВ",
        "statistic_bound": "межа",
        "level_bound": "межа",
        "published_max": "макс.",
        "published_typ": "тип.",
        "published_unstated": "рівень не вказано",
        "grade_navigation": "навігаційний",
        "grade_tactical": "тактичний",
        "grade_industrial": "промисловий",
        "grade_consumer": "побутовий",
        "kind_imu": "інерціальний блок",
        "kind_gyro": "гіроскоп",
        "kind_accelerometer": "акселерометр",
        "tech_RLG": "ЛГ",
        "tech_FOG": "ВОГ",
        "tech_MEMS": "МЕМС",
        "tech_HRG": "ХТГ",
        "tech_DTG": "ДНГ",
        "tech_quartz": "кварцові",
        "tech_other": "інша",
        "conv_repeatability": "невідтворюваність",
        "conv_unqualified": "без уточнення",
        "conv_allan_minimum": "мінімум девіації Аллана",
        "conv_ieee_b": "коефіцієнт B (IEEE 952)",
        "conv_average_std": "СКВ середніх за τ",
        "conv_angle_random_walk": "коефіцієнт випадкового відходу",
        "conv_density_two_sided": "двостороння густина шуму",
        "conv_density_one_sided": "одностороння густина шуму",
        "conv_pulse_value": "ціна імпульсу",
        "conv_allan_q": "коефіцієнт Q Аллана",
        "verdict_met": "виконано",
        "verdict_not_met": "не виконано",
        "verdict_impossible": "неможливо",
        "verdict_not_assessed": "не оцінено",
        "verdict_met (partial)": "виконано (частково)",
        "verdict_not_met (partial)": "не виконано (частково)",
        "verdict_undecided": "не вирішено",
        "scenario_base": "основний",
        "scen_latitude": "широта",
        "scen_gravity": "сила тяжіння",
        "scen_time": "час",
        "scen_max_tilt": "нахил",
        "scen_heading": "курс",
        "scen_configuration": "склад",
        "scen_algorithm": "алгоритм",
        "scen_positions": "положення",
        "scen_index_time": "час повороту",
        "scen_index_axis": "вісь повороту",
        "scen_same": "як у ТЗ",
        "gravity_given": "задано",
        "heading_worst_value": "найгірший",
        "group_gyros_rlg": "Лазерні гіроскопи (ЛГ)",
        "group_accels_rlg": "Акселерометри (АК)",
        "group_gyros_tech": "Гіроскопи ({tech})",
        "group_accels_tech": "Акселерометри ({tech})",
        "group_gyros_plain": "Гіроскопи",
        "group_accels_plain": "Акселерометри",
        "group_indexing": "Поворотний пристрій",
        "config_three": "трьохосьовий",
        "config_single": "одноосьовий",
        "config_sensors": "{axes}: {gyros} + {accels}",
        "three_gyros": "три гіроскопи",
        "three_accels": "три акселерометри",
        "one_gyro": "один гіроскоп",
        "one_accel": "один акселерометр",
        "sensors_tech": "{sensors} ({tech})",
        "symbol_gyro": "гіроскоп {symbol}",
        "symbol_accel": "акселерометр {symbol}",
        "symbol_indexing": "поворот {symbol}",
        "sweep_title": "ΔA залежно від параметра {field}",
        "field_site.latitude": "«широта»",
        "field_alignment.time": "«час виставки»",
        "field_alignment.max_tilt": "«нахил»",
        "field_alignment.heading": "«курс»",
        "diff_rss": "СКВ",
        "id_col": "Код",
        "sim_title": "моделювання в часовій області",
        "sim_operating_point": "Умови",
        "sim_latitude": "Широта φ",
        "sim_time": "час осереднення T",
        "sim_turns_included": "включно з поворотами",
        "sim_tilt": "нахил ±{tilt} (знаки тангажа і крену розігруються в кожному досліді)",
        "sim_heading_worst": "курс найгірший, моделюється при A = {heading}",
        "sim_heading": "курс ψ = {heading}",
        "sim_simulation": "Моделювання",
        "sim_runs_line": "дослідів: {runs}, початкове число {seed}, {rate} ({samples} відліків на дослід і канал)",
        "sim_method": "У кожному досліді розігруються задані похибки (нормально на рівні 1σ або рівномірно для межі), з ними інтегруються істинна кутова швидкість Землі та уявне прискорення, накопичені кут і швидкість квантуються цінами імпульсів з випадковою початковою фазою, {rest}.",
        "sim_turn_axis_case": "осі z корпусу",
        "sim_turn_axis_levelled": "місцевої вертикалі (горизонтований стіл)",
        "sim_method_turns": "блок повертається навколо {axis} між положеннями на задані кути (з похибкою кута кожної зупинки), відліки під час повороту відкидаються, а дрейфи й блукання зміщень тривають, прирости в кожному положенні осереднюються ({dwell}, лічильник починається з випадкової фази), положення демодулюються заданими кутами і виконується алгоритм виставки процедури",
        "sim_method_one": "прирости осереднюються за T і виконується алгоритм виставки",
        "sim_azimuth_error": "Похибка азимута",
        "sim_mean": "Середнє, ′",
        "sim_max": "макс.",
        "sim_simulated": "Моделювання",
        "sim_expectation": "Очікування за строгою моделлю для цих розіграшів",
        "sim_analytic_rss": "Аналітично, модель {model}, СКВ",
        "sim_analytic_sum": "Аналітично, модель {model}, арифметична сума",
        "sim_expectation_note": "Очікування за строгою моделлю — модель першого порядку з незалежними розіграшами по осях (СКВ по осях, середнє лінійного дрейфу ½, квантування 1/√6 по осі), осереднена за сполученнями знаків нахилу, що траплялися в дослідах; значення моделі {model} — значення звіту (найгірше сполучення знаків по осях), рівень 1σ.",
        "sim_requirement_at_confidence": "з довірчою ймовірністю {p} (двосторонньою)",
        "sim_requirement_at_sigma": "на рівні {sigma}σ",
        "sim_simulated_quantile": "Модельований квантиль {p} для |ΔA|",
        "sim_simulated_sigma": "Модельоване значення {sigma}σ (СКЗ × {sigma})",
        "sim_interval": "95-відсотковий інтервал [{low}, {high}] за {runs} дослідами",
        "sim_interval_method_bootstrap_t": "95-відсоткові інтервали СКЗ побудовано бутстрепом-t за дослідами (логарифм середнього квадрата, нормований за вибірковим m₄/m₂²); вони не припускають гауссових похибок.",
        "sim_interval_method_bootstrap_t_or_chi2": "95-відсоткові інтервали СКЗ побудовано бутстрепом-t за дослідами (логарифм середнього квадрата, нормований за вибірковим m₄/m₂²); вони не припускають гауссових похибок. За такої малої кількості дослідів кожен розширено щонайменше до інтервалу χ² для гауссових похибок.",
        "sim_verdict_met": "виконано",
        "sim_verdict_not_met": "НЕ виконано",
        "sim_verdict_undecided": "не вирішено",
        "sim_why_met": "увесь інтервал у межах вимоги",
        "sim_why_not_met": "увесь інтервал перевищує вимогу",
        "sim_why_undecided": "інтервал містить вимогу; вирішать приблизно {runs} дослідів",
        "sim_per_term": "За складовими",
        "sim_per_term_note": "По одній похибці (решта нульові), ті самі початкові числа. Моделювання: СКЗ ΔA за дослідами; очікування: за строгою моделлю (квантування з кінцевою фазою, яку задає істинна швидкість); аналітично: модель {model}, 1σ.",
        "sim_col_simulated_rms": "СКЗ моделювання, ′ (95-відсотковий інтервал)",
        "sim_col_expected": "Очікування, ′",
        "sim_col_sigma": "Аналітично, за СКВ, ′",
        "sim_col_bound": "Аналітично, межа, ′",
        "sim_col_ratio_sigma": "Моделювання / за СКВ",
        "sim_col_ratio_bound": "Моделювання / межа",
        "sim_analytic_note": "Аналітичні внески ({model}, 1σ); щоб моделювати кожну похибку окремо, запустіть з `--per-term`.",
        "sim_col_analytic": "Аналітично, ′",
        "sim_col_analytic_1s": "Аналітично, ′ (1σ)",
        "sim_col_simulated": "Моделювання, ′",
        "sim_histogram_alt": "Гістограма модельованої похибки азимута",
        "sim_histogram_alt_ns": "Гістограма модельованої похибки азимута та A(t) дослідження шуму",
        "sim_runs": "Досліди",
        "sim_runs_value": "{runs} (початкове число {seed}), {rate}, {samples} відліків на дослід і канал",
        "sim_signs": "знаки розігруються в кожному досліді",
        "sim_heading_worst_at": "найгірший, моделюється при A = {heading}",
        "sim_turns_detail": "моделювання: осереднення {dwell} у кожному положенні, відліки поворотів відкидаються, положення демодулюються заданими кутами",
        "sim_requirement_line": "ΔA ≤ {target} на рівні {sigma}σ; моделювання {simulated}",
        "sim_histogram_caption": "Модельовані похибки азимута в {runs} дослідах з аналітичними позначками ±1σ/±3σ.",
        "sim_noise_caption": "A(t) одного запису для п'яти способів обробки та смуга ±вимога.",
        "sim_plot_runs": "досліди",
        "sim_plot_error": "похибка азимута, кут. хв",
        "sim_plot_strict": "очікування за строгою моделлю",
        "sim_plot_model_rss": "{model}, СКВ",
        "sim_plot_time": "час t, с",
        "sim_plot_a": "A(t) − A, кут. хв",
        "model_name_paper": "модель статті",
        "model_name_strict": "строга модель",
        "sim_plot_simulated": "моделювання, дослідів: {runs}",
        "sim_plot_title": "{name}: похибка азимута",
        "plot_group_gyro": "гіроскоп",
        "plot_group_accel": "акселерометр",
        "plot_group_indexing": "поворот",
        "ns_title": "Дослідження шуму ЛГ",
        "ns_title_paper": "Дослідження шуму ЛГ (розділ статті «Погрешности ЛГ – случайные функции времени»)",
        "ns_setup": "Блок у горизонті, вихід ЛГ {rate} із шумом знімання амплітуди (3σ) {amplitude} на відлік, ціна імпульсу μ = {pulse}, зміщення нуля в запуску дрейфує до {bias} за запис {duration}; записів: {records}. Кожен спосіб оцінює швидкість щосекунди за даними на [0, t]. δA = 3σ A(t) за записами і середнє A (похибка відносно істинного курсу) при t = {at}; час готовності — час, після якого δA лишається ≤ {target}. Згладжування: ковзне середнє за {samples} відліками ({smoothing}); відсікання: {clip} відліків замінюються середнім.",
        "ns_setup_short": "Вихід ЛГ {rate}, амплітуда шуму знімання (3σ) {amplitude} на відлік; записів: {records}; δA = 3σ A(t) за записами при t = {at}; готовність: δA лишається ≤ {target}.",
        "ns_scenario_head": "R = {rw}; σ шуму знімання = {readout}, виміряна амплітуда виходу {amplitude}",
        "ns_method": "Спосіб",
        "ns_delta_at": "δA при {t}, ′",
        "ns_mean_a": "Середнє A, ′",
        "ns_readiness": "Готовність, с",
        "ns_not_reached": "не досягнуто",
        "ns_gain": "Без обробки проти згладжування з осередненням: відношення δA {gain}",
        "ns_gain_time": ", відношення часу готовності {gain}",
        "ns_paper_head": "Порівняння зі статтею.",
        "ns_paper": "У статті δA = {raw} → {smoothed} ({ratio}×) зі збереженням середнього ({raw_mean} → {smoothed_mean}) і скороченням часу готовності на порядок; проріджування не дає виграшу; відсікання знижує δA до {clipped}, але зсуває середнє до {clipped_mean}; метод найменших квадратів залишає δA ({ls}) і зсуває середнє ({ls_mean}). Чому моделювання дає такий результат:",
        "ns_why_integrates": "ЛГ інтегрує: його вихід — лік імпульсів, тому середнє приростів на [0, t] — різниця ліку, поділена на t. Білий шум знімання (за кутом) входить у просте середнє лише через дві крайні точки, як √2·σ/t; білий шум *швидкості* (випадковий відхід R) — як R/√t.",
        "ns_why_decimation": "**Проріджування** (читання лічильника з частотою 1 Гц) зберігає крайні точки і тому нічого не змінює: тут збігається з обробкою без змін, у статті — «практично не дає результату».",
        "ns_why_smoothing": "**Згладжування з ковзним середнім** зважує прирости трапецією: шум знімання на кожному кінці осереднюється за M відліками, його внесок падає аж до √M = {gain} разів (менше, де квантування майже сталого кута не біле), а лінійний фільтр зберігає середнє. Білий шум швидкості він зменшити не може — для нього просте середнє вже оптимальне: де переважає випадковий відхід, згладжування нічого не дає. {ratio}× і «на порядок» у статті відповідають ЛГ з переважним шумом знімання; довжина згладжування, вікно осереднення, широта і поділ шуму на шум знімання та випадковий відхід у статті не вказані, тому відтворюється лише тенденція, а не значення.",
        "ns_why_clipping": "**Відсікання** окремих відліків розриває пари протилежних приростів, які створює шум знімання (завищений відлік змінюється заниженим): кожен замінений відлік залишає в сумі половину пари, і похибка зростає, а не падає. Меншу δA після відсікання в статті із шумом знімання не відтворено; зсув середнього — відтворено.",
        "ns_why_least_squares": "**Пряма методу найменших квадратів**, узята в поточний момент, найсильніше зважує крайні відліки: шум не падає (зростає приблизно вдвічі), а дрейфуюче зміщення екстраполюється і зсуває середнє, як у статті.",
        "ns_paper_short": "У статті: δA {raw} → {smoothed} при згладжуванні з осередненням, час готовності скорочується на порядок.",
        "s_ns_raw": "просте осереднення",
        "s_ns_decimated": "проріджування {num} Гц → 1 Гц",
        "s_ns_clipped": "відсікання викидів",
        "s_ns_least_squares": "лінійний метод найменших квадратів",
        "s_ns_smoothed": "згладжування + ковзне середнє",
        "s_not_given": "`{id}` не задано: вважається нульовою.",
        "s_partial_headline": "Часткова оцінка: для {num} з {num2} похибок немає значення ні в технічному описі, ні в ТЗ; вони вважаються нульовими, і висновок їх не охоплює: {ids}.",
        "s_given_at": "`{id}` задано на рівні {level}; зведено до рівня {level2}.",
        "s_characteristic": "`{id}` — характеристика, моделюється як задано ({num} {unit}), а не як значення рівня {level}.",
        "s_heading_worst": "Найгірший курс моделюється при A = 45° (ψ' = 45°).",
        "s_turned": "Блок повертається між положеннями ({procedure}): один запис тривалістю {num} с від увімкнення, осереднення {num2} с у кожному положенні, відліки поворотів відкидаються, положення демодулюються заданими кутами.",
        "s_in_run_law": "Зміщення нуля в запуску моделюється за законом `{law}` (w = {num}), а не з вагою моделі `in_run_weight` = {num2}.",
        "s_procedure_one": "одне положення",
        "s_procedure_many": "положень: {num} ({angles})",
        "s_procedure_many_turn": "положень: {num} ({angles}), {num2} с на поворот",
        "s_against": "{name} за ТЗ «{name2}»",
        "s_sensor_values": "Значення похибок датчиків з технічного опису {file} ({name}).",
        "s_sensor_values_plain": "Значення похибок датчиків з технічного опису {file}.",
        "s_sensor_values_two": "Значення похибок гіроскопів з технічного опису {file} ({name}); акселерометрів — з технічного опису {file2} ({name2}).",
        "s_gravity_normal": "нормальна сила тяжіння WGS-84 (формула Сомільяни, на поверхні еліпсоїда)",
        "s_paper_one_position": "форма `paper` описує одне положення",
        "s_first_order": "перше наближення незастосовне: {text}",
        "s_first_order_term": "`{id}` (точно/перше наближення {num})",
        "s_first_order_total": "сума найгірших знаків {num}° перевищує 5°",
        "s_first_order_ratio": "сума найгірших знаків (точно/перше наближення {num})",
        "s_first_order_population": "СКВ за сукупністю приладів (точно/перше наближення {num})",
        "s_first_order_population_plain": "СКВ за сукупністю приладів",
        "s_impossible_term": "гірокомпасування неможливе: `{id}` = {num} {unit} дає похибку горизонтальної складової швидкості {num2} °/год ≥ горизонтальної складової швидкості Землі {num3} °/год на широті {num4}°",
        "s_impossible_term_plain": "гірокомпасування неможливе: `{id}` дає похибку горизонтальної складової швидкості {num2} °/год ≥ горизонтальної складової швидкості Землі {num3} °/год на широті {num4}°",
        "s_impossible_total": "гірокомпасування неможливе: похибки разом дають похибку горизонтальної складової швидкості {num2} °/год ≥ горизонтальної складової швидкості Землі {num3} °/год на широті {num4}°",
        "s_impossible_fraction": "гірокомпасування неможливе для {num} % приладів: похибка горизонтальної складової швидкості робить їхній азимут невизначеним (горизонтальна складова швидкості Землі {num2} °/год на широті {num3}°; межа {num4} %)",
        "s_ceilings": "Діють верхні межі {ids}: коли всі вільні похибки на верхніх межах, сумарна похибка розподілу {num}′, тож вимога {num2}′ виконується із запасом {num3}′.",
        "s_held_zero": "`{id}` не вільна і не задана: у розподілі вважається нульовою.",
        "s_range_requirement": "Вимога {form} у діапазоні широт від {num}° до {num2}°: допуски виконуються на кожній широті діапазону ({num3} широт сітки як обмеження, перевірка на сітці 0,1° навколо найбільшої: найгірше відношення підсумку до вимоги {num4}); розподіл визначається широтою φ = {num5}°.",
        "s_range_shown_closest": "Бюджет показано для φ = {num}°, де датчики ТЗ найближчі до вимоги (вимога там {num2}′).",
        "s_range_shown_binding": "Бюджет показано для визначальної широти φ = {num}° (вимога там {num2}′).",
        "s_sec_form": "{num}′ · sec φ",
        "s_tolerances_method": "збалансований розподіл ТЗ (критерій {objective}, розв'язок {method}, варіантів умов: {num})",
        "s_tolerances_method_many": "збалансований розподіл ТЗ (критерій {objective}, розв'язок {method}, варіантів умов: {num})",
        "s_published_as": "{ids}: в описі — «{level}», прийнято як {level2} (`sigma_map` опису).",
        "s_no_gyro_terms": "Немає похибок гіроскопів: в описі кандидата немає гіроскопів; об'єднайте його з іншим описом (`--gyro GYRO.yaml --accel ACCEL.yaml`).",
        "s_no_accel_terms": "Немає похибок акселерометрів: в описі кандидата немає акселерометрів; об'єднайте його з іншим описом (`--gyro GYRO.yaml --accel ACCEL.yaml`).",
        "s_not_assessed_left": "Не оцінено похибок: {num}; висновок стосується лише оцінених, які залишають на них разом {num2}′ бюджету.",
        "s_not_assessed_none": "Не оцінено похибок: {num}; оцінені похибки вже вичерпали весь бюджет.",
        "s_given_as": "`{id}`: задано як «{kind}» × {num} ({text}).",
        "s_given_as_plain": "`{id}`: задано як «{kind}» ({text}).",
        "s_converted": "`{id}`: зведено до рівня {level2} (в описі — {level}; × {num}).",
        "s_converted_plain": "`{id}`: зведено до рівня {level2} (в описі — {level}).",
        "s_band": "`{id}`: густина, виміряна в смузі {num}–{num2} Гц, прийнята за білий шум; це не коефіцієнт випадкового відходу за Алланом.",
        "s_as_stated": "`{id}`: як зазначено в описі: «{data}».",
        "s_assumption": "`{id}`: припущення (з опису): «{data}».",
        "s_not_stated": "`{id}` не вказано: не оцінено.",
        "s_no_gyro_sheet": "`{id}`: немає опису гіроскопів.",
        "s_no_accel_sheet": "`{id}`: немає опису акселерометрів.",
        "s_in_run_not_repeatability": "Зазначена в описі стабільність зміщення нуля в запуску — не невідтворюваність від запуску до запуску.",
        "s_balanced_tolerance": "Узгоджений допуск {qty}.",
        "s_balanced_tolerance_alone": "Узгоджений допуск {qty}; сама вона могла б становити не більше {qty2}.",
        "s_density_check": "{file}: у розділі `other` «{name}» ({data}) становить {num}× коефіцієнта випадкового відходу як двостороння густина і {num2}× як одностороння: розбіжність понад 10 % в обох випадках",
        "s_noise_with_rw": "з випадковим відходом з ТЗ",
        "s_noise_readout": "лише шум знімання",
        "conv_meaning_repeatability": "невідтворюваність зміщення нуля від запуску до запуску: сама похибка моделі",
        "conv_meaning_unqualified": "значення зміщення нуля, яке опис не відносить ні до невідтворюваності, ні до зміщення в запуску; оцінюється як невідтворюваність — похибка, до якої статичне гірокомпасування найчутливіше (зазначено в порівнянні як припущення)",
        "conv_meaning_allan_minimum": "мінімум кривої девіації Аллана («нестабільність зміщення» більшості описів); B = σ_мин / 0,6643 = 1,505 σ_мин",
        "conv_meaning_ieee_b": "сам коефіцієнт нестабільності зміщення B за IEEE Std 952",
        "conv_meaning_average_std": "СКВ середніх за τ секунд у запуску (потрібно вказати `tau`); береться безпосередньо як зміна зміщення в запуску δω на рівні 1σ",
        "conv_meaning_angle_random_walk": "коефіцієнт випадкового відходу N (наприклад, °/√год; нахил −½ девіації Аллана при τ = 1 в одиницях часу): сама похибка моделі",
        "conv_meaning_density_two_sided": "двостороння густина білого шуму швидкості (наприклад, °/с/√Гц): дорівнює N",
        "conv_meaning_density_one_sided": "одностороння густина шуму швидкості (спектроаналізатора): × 1/√2 до N",
        "conv_meaning_pulse_value": "вага одного вихідного імпульсу (приросту кута або швидкості): сама похибка моделі",
        "conv_meaning_allan_q": "коефіцієнт шуму квантування Q за Алланом (σ = √3·Q/τ, IEEE Std 952, додаток C) імпульсного виходу: μ = √12·Q = 3,464 Q (якщо шум — округлення до імпульсу, рівномірне в межах імпульсу)",
    },
}
for _lang, _entries in _REVIEW_MESSAGES.items():
    _MESSAGES[_lang].update(_entries)

_ALLAN_MESSAGES: dict[str, dict[str, str]] = {
    # The verdict of ``gyroreq allan --mask SPEC`` (:func:`gyroreq.analyses.allan.mask_statement`):
    # on the terminal, in the datasheet's ``mask`` field and on the HTML page.
    "en": {
        "allan_mask_met": "mask {spec}: met — {items} ({basis})",
        "allan_mask_not_met": "mask {spec}: not met — {items} ({basis})",
        "allan_mask_not_assessed": "mask {spec}: not assessed — {items}",
        "allan_mask_basis": "the fitted values against the spec's 1σ tolerances",
        "allan_mask_nothing": "the spec allocates none of N, B, K",
        "allan_mask_le": "{name} {value} ≤ {tolerance}",
        "allan_mask_gt": "{name} {value} > {tolerance}",
        "allan_mask_axis": "{name} (axis {axis})",
        "allan_mask_undetected_le": "{name} not detected (upper limit {value} ≤ {tolerance})",
        "allan_mask_undetected_gt": ("{name} not detected (upper limit {value} > {tolerance}: "
                                     "undecided)"),
        "allan_mask_above": ("the measured Allan deviation is above the mask at τ = {tau} (axis "
                             "{axis}, × {ratio}): shown, not judged"),
        # The HTML page of ``gyroreq allan --html`` (templates/allan.html.j2).
        "allan_page_title": "Allan deviation of {file}",
        "allan_page_log": ("{file} (sha256 {sha}): {kind} samples in {unit} (the unit {stated}), "
                           "{rate}, {samples} samples ({duration}), axes {axes}; sensor {sensor}."),
        "allan_kind_rate": "rate",
        "allan_kind_increment": "increment",
        "allan_unit_header": "stated in the log's header",
        "allan_unit_option": "given by --unit",
        "allan_coefficients": "Fitted coefficients",
        "allan_col_axis": "axis",
        "allan_col_coefficient": "coefficient",
        "allan_col_unit": "unit",
        "allan_col_value": "value",
        "allan_col_interval_68": "68.3 % interval",
        "allan_col_interval_9973": "99.73 % interval",
        "allan_col_edf": "edf ν",
        "allan_col_tau_fitted": "τ fitted",
        "allan_col_overbound": "overbound",
        "allan_col_adev": "ADEV ({unit})",
        "allan_col_1sigma": "1σ interval",
        "allan_col_edf_point": "edf",
        "allan_col_fitted": "fitted",
        "allan_not_significant": "{value} (not significant)",
        "allan_not_detected": "not detected",
        "allan_name_gyro_Q": "angle quantisation noise Q",
        "allan_name_gyro_N": "angle random walk N",
        "allan_name_gyro_B": "bias instability B",
        "allan_name_gyro_K": "rate random walk K",
        "allan_name_accel_Q": "velocity quantisation noise Q",
        "allan_name_accel_N": "velocity random walk N",
        "allan_name_accel_B": "bias instability B",
        "allan_name_accel_K": "acceleration random walk K",
        "allan_method_kind_rate": "rate samples (data_type freq)",
        "allan_method_kind_increment": "angle increments cumulated to the angle (data_type phase)",
        "allan_method": ("Overlapping Allan deviation (allantools.oadev, {kind}) at octave tau up to "
                         "a quarter of the record; Greenhall's edf per tau for the dominant noise "
                         "type; weighted NNLS of sigma^2 = 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + "
                         "K^2 tau/3 (IEEE Std 952-1997 Annex C), weights 1/SD of each sigma^2 from "
                         "its edf on the fitted curve. Intervals: 68.3 %, from a parametric "
                         "bootstrap: {replicas} Allan curves re-simulated from the fitted "
                         "coefficients (chi-square estimates of Greenhall's edf, correlated between "
                         "tau as the fitted noise makes them), refitted, bootstrap-t on log c; N's "
                         "interval widened by a model-error allowance, the flicker floor's share of "
                         "sigma^2 at the shortest tau relative to the white term's."),
        "allan_q_kept": "Q is kept only when significant (ĉ > 2 SD).",
        "allan_mask_heading": "Spec mask",
        "allan_mask_intro": ("{name} ({file}): the ADEV of a process at the allocated tolerances, "
                             "at 1σ (the requirement's level is {level}σ; a kσ tolerance is "
                             "divided by k)."),
        "allan_mask_no_term": "{name}: no such term in the model; not in the mask",
        "allan_mask_not_allocated": "{term}: not allocated (the spec does not give it); not in the mask",
        "allan_mask_unbounded": "{term}: unbounded tolerance; not in the mask",
        "allan_plot": "Plot",
        "allan_points": "Points",
        "allan_datasheet": "Datasheet",
        "allan_datasheet_line": "{vendor} {model}, grade {grade}.",
        "allan_datasheet_notes": "The datasheet's notes: its `notes` field.",
    },
    "ru": {
        "allan_mask_met": "маска {spec}: выполнена — {items} ({basis})",
        "allan_mask_not_met": "маска {spec}: не выполнена — {items} ({basis})",
        "allan_mask_not_assessed": "маска {spec}: не оценена — {items}",
        "allan_mask_basis": "значения из аппроксимации против допусков ТЗ на уровне 1σ",
        "allan_mask_nothing": "ТЗ не задаёт допусков ни на N, ни на B, ни на K",
        "allan_mask_le": "{name} {value} ≤ {tolerance}",
        "allan_mask_gt": "{name} {value} > {tolerance}",
        "allan_mask_axis": "{name} (ось {axis})",
        "allan_mask_undetected_le": "{name} не обнаружен (верхняя граница {value} ≤ {tolerance})",
        "allan_mask_undetected_gt": ("{name} не обнаружен (верхняя граница {value} > {tolerance}: "
                                     "не решено)"),
        "allan_mask_above": ("измеренная девиация Аллана выше маски при τ = {tau} (ось {axis}, "
                             "× {ratio}): показано, но не оценивается"),
        "allan_page_title": "Девиация Аллана: {file}",
        "allan_page_log": ("{file} (SHA-256 {sha}): {kind} в {unit} (единица {stated}), {rate}, "
                           "{samples} отсчётов ({duration}), оси {axes}; датчик: {sensor}."),
        "allan_kind_rate": "отсчёты скорости",
        "allan_kind_increment": "приращения",
        "allan_unit_header": "указана в заголовке журнала",
        "allan_unit_option": "задана параметром `--unit`",
        "allan_coefficients": "Найденные коэффициенты",
        "allan_col_axis": "ось",
        "allan_col_coefficient": "коэффициент",
        "allan_col_unit": "единица",
        "allan_col_value": "значение",
        "allan_col_interval_68": "интервал 68,3 %",
        "allan_col_interval_9973": "интервал 99,73 %",
        "allan_col_edf": "ν (число степеней свободы)",
        "allan_col_tau_fitted": "τ аппроксимации",
        "allan_col_overbound": "коэффициент запаса",
        "allan_col_adev": "девиация Аллана ({unit})",
        "allan_col_1sigma": "интервал 1σ",
        "allan_col_edf_point": "ν",
        "allan_col_fitted": "в аппроксимации",
        "allan_not_significant": "{value} (не значим)",
        "allan_not_detected": "не обнаружен",
        "allan_name_gyro_Q": "шум квантования угла Q",
        "allan_name_gyro_N": "случайное блуждание угла N",
        "allan_name_gyro_B": "нестабильность смещения B",
        "allan_name_gyro_K": "случайное блуждание угловой скорости K",
        "allan_name_accel_Q": "шум квантования скорости Q",
        "allan_name_accel_N": "случайное блуждание скорости N",
        "allan_name_accel_B": "нестабильность смещения B",
        "allan_name_accel_K": "случайное блуждание ускорения K",
        "allan_method_kind_rate": "отсчёты скорости, `data_type freq`",
        "allan_method_kind_increment": "приращения угла, накопленные в угол, `data_type phase`",
        "allan_method": ("Перекрывающаяся девиация Аллана (`allantools.oadev`, {kind}) при τ через "
                         "октаву до четверти длины записи; число степеней свободы по Гринхоллу для "
                         "каждого τ по преобладающему типу шума; взвешенный МНК с неотрицательными "
                         "коэффициентами для σ² = 3Q²/τ² + N²/τ + (2 ln2/π) B² + K² τ/3 "
                         "(IEEE Std 952-1997, приложение C), веса — 1/СКО каждого σ² по его числу "
                         "степеней свободы на найденной кривой. Интервалы: 68,3 %, по "
                         "параметрическому бутстрепу: {replicas} кривых Аллана, заново смоделированных "
                         "по найденным коэффициентам (оценки χ² с числом степеней свободы по "
                         "Гринхоллу, коррелированные между τ так, как их связывает найденный шум), "
                         "аппроксимированы заново, бутстреп-t по ln c; интервал N расширен допуском "
                         "на ошибку модели — долей фликкер-шума в σ² при наименьшем τ относительно "
                         "доли белого шума."),
        "allan_q_kept": "Q оставлен, только если он значим (ĉ > 2 СКО).",
        "allan_mask_heading": "Маска ТЗ",
        "allan_mask_intro": ("{name} ({file}): девиация Аллана процесса с распределёнными допусками, "
                             "на уровне 1σ (уровень требования {level}σ; допуск kσ делится на k)."),
        "allan_mask_no_term": "{name}: такого члена нет в модели; не входит в маску",
        "allan_mask_not_allocated": "`{term}`: не распределён (ТЗ его не задаёт); не входит в маску",
        "allan_mask_unbounded": "`{term}`: допуск не ограничен; не входит в маску",
        "allan_plot": "График",
        "allan_points": "Точки",
        "allan_datasheet": "Паспорт датчика",
        "allan_datasheet_line": "{vendor} {model}, класс: {grade}.",
        "allan_datasheet_notes": "Примечания паспорта (на английском) — в его поле `notes`.",
    },
    "uk": {
        "allan_mask_met": "маска {spec}: виконана — {items} ({basis})",
        "allan_mask_not_met": "маска {spec}: не виконана — {items} ({basis})",
        "allan_mask_not_assessed": "маска {spec}: не оцінена — {items}",
        "allan_mask_basis": "значення з апроксимації проти допусків ТЗ на рівні 1σ",
        "allan_mask_nothing": "ТЗ не задає допусків ні на N, ні на B, ні на K",
        "allan_mask_le": "{name} {value} ≤ {tolerance}",
        "allan_mask_gt": "{name} {value} > {tolerance}",
        "allan_mask_axis": "{name} (вісь {axis})",
        "allan_mask_undetected_le": "{name} не виявлено (верхня межа {value} ≤ {tolerance})",
        "allan_mask_undetected_gt": ("{name} не виявлено (верхня межа {value} > {tolerance}: "
                                     "не вирішено)"),
        "allan_mask_above": ("виміряна девіація Аллана вища за маску при τ = {tau} (вісь {axis}, "
                             "× {ratio}): показано, але не оцінюється"),
        "allan_page_title": "Девіація Аллана: {file}",
        "allan_page_log": ("{file} (SHA-256 {sha}): {kind} в {unit} (одиниця {stated}), {rate}, "
                           "{samples} відліків ({duration}), осі {axes}; датчик: {sensor}."),
        "allan_kind_rate": "відліки швидкості",
        "allan_kind_increment": "прирости",
        "allan_unit_header": "вказана в заголовку журналу",
        "allan_unit_option": "задана параметром `--unit`",
        "allan_coefficients": "Знайдені коефіцієнти",
        "allan_col_axis": "вісь",
        "allan_col_coefficient": "коефіцієнт",
        "allan_col_unit": "одиниця",
        "allan_col_value": "значення",
        "allan_col_interval_68": "інтервал 68,3 %",
        "allan_col_interval_9973": "інтервал 99,73 %",
        "allan_col_edf": "ν (число ступенів свободи)",
        "allan_col_tau_fitted": "τ апроксимації",
        "allan_col_overbound": "коефіцієнт запасу",
        "allan_col_adev": "девіація Аллана ({unit})",
        "allan_col_1sigma": "інтервал 1σ",
        "allan_col_edf_point": "ν",
        "allan_col_fitted": "в апроксимації",
        "allan_not_significant": "{value} (не значущий)",
        "allan_not_detected": "не виявлено",
        "allan_name_gyro_Q": "шум квантування кута Q",
        "allan_name_gyro_N": "випадкове блукання кута N",
        "allan_name_gyro_B": "нестабільність зміщення B",
        "allan_name_gyro_K": "випадкове блукання кутової швидкості K",
        "allan_name_accel_Q": "шум квантування швидкості Q",
        "allan_name_accel_N": "випадкове блукання швидкості N",
        "allan_name_accel_B": "нестабільність зміщення B",
        "allan_name_accel_K": "випадкове блукання прискорення K",
        "allan_method_kind_rate": "відліки швидкості, `data_type freq`",
        "allan_method_kind_increment": "прирости кута, накопичені в кут, `data_type phase`",
        "allan_method": ("Перекривна девіація Аллана (`allantools.oadev`, {kind}) при τ через "
                         "октаву до чверті довжини запису; число ступенів свободи за Грінголлом для "
                         "кожного τ за переважним типом шуму; зважений МНК з невід'ємними "
                         "коефіцієнтами для σ² = 3Q²/τ² + N²/τ + (2 ln2/π) B² + K² τ/3 "
                         "(IEEE Std 952-1997, додаток C), ваги — 1/СКВ кожного σ² за його числом "
                         "ступенів свободи на знайденій кривій. Інтервали: 68,3 %, за "
                         "параметричним бутстрепом: {replicas} кривих Аллана, заново змодельованих "
                         "за знайденими коефіцієнтами (оцінки χ² з числом ступенів свободи за "
                         "Грінголлом, корельовані між τ так, як їх пов'язує знайдений шум), "
                         "апроксимовані заново, бутстреп-t за ln c; інтервал N розширено допуском "
                         "на похибку моделі — часткою фліккер-шуму в σ² при найменшому τ відносно "
                         "частки білого шуму."),
        "allan_q_kept": "Q залишено, лише якщо він значущий (ĉ > 2 СКВ).",
        "allan_mask_heading": "Маска ТЗ",
        "allan_mask_intro": ("{name} ({file}): девіація Аллана процесу з розподіленими допусками, "
                             "на рівні 1σ (рівень вимоги {level}σ; допуск kσ ділиться на k)."),
        "allan_mask_no_term": "{name}: такого члена немає в моделі; не входить до маски",
        "allan_mask_not_allocated": "`{term}`: не розподілено (ТЗ його не задає); не входить до маски",
        "allan_mask_unbounded": "`{term}`: допуск не обмежено; не входить до маски",
        "allan_plot": "Графік",
        "allan_points": "Точки",
        "allan_datasheet": "Паспорт датчика",
        "allan_datasheet_line": "{vendor} {model}, клас: {grade}.",
        "allan_datasheet_notes": "Примітки паспорта (англійською) — у його полі `notes`.",
    },
}
for _lang, _entries in _ALLAN_MESSAGES.items():
    _MESSAGES[_lang].update(_entries)

SENTENCE_KEYS: tuple[str, ...] = tuple(k for k in _REVIEW_MESSAGES["en"]
                                       if k.startswith(("s_", "conv_meaning_")))
"""The message keys whose English text is a sentence the program writes into a document (a
remark, a warning, a reason): :meth:`Translator.text` recognises it and writes it in the
report's language."""


_SLOTS = {
    "id": r"[a-z]+\.[a-z_]+",
    "ids": r"[a-z]+\.[a-z_]+(?:, [a-z]+\.[a-z_]+)*",
    "num": r"[-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?",
    "unit": r"\S+",
    "qty": r"[-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)? \S+",
}
"""What each kind of placeholder of a sentence matches (the kind is the name without its
digits: ``{num2}`` is a ``num``); any other placeholder matches any text."""

_PLACEHOLDER = re.compile(r"\{([a-z_]+?)(\d*)\}")
_NUMBER_IN_TEXT = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w.])")


@cache
def _sentence_patterns() -> tuple[tuple[str, re.Pattern[str]], ...]:
    """(key, regex) of every sentence (:data:`SENTENCE_KEYS`), from its English text."""
    out = []
    for key in SENTENCE_KEYS:
        template = _MESSAGES["en"][key]
        parts, pos = [], 0
        for match in _PLACEHOLDER.finditer(template):
            parts.append(re.escape(template[pos:match.start()]))
            name, kind = match.group(1) + match.group(2), match.group(1)
            parts.append(f"(?P<{name}>{_SLOTS.get(kind, '.+?')})")
            pos = match.end()
        parts.append(re.escape(template[pos:]))
        out.append((key, re.compile("".join(parts), re.DOTALL)))
    # the most specific first: the longest fixed text
    out.sort(key=lambda item: -len(_PLACEHOLDER.sub("", _MESSAGES["en"][item[0]])))
    return tuple(out)


_TECHNOLOGY_GROUPS = {"gyro": "gyros", "accel": "accels"}


class Translator:
    """Look up report wording for one language (English for anything missing)."""

    def __init__(self, lang: str = "en") -> None:
        if lang not in LANGUAGES:
            raise ValueError(f"unknown language {lang!r}; expected one of {', '.join(LANGUAGES)}")
        self.lang = lang

    def __call__(self, key: str, **fields: object) -> str:
        text = _MESSAGES[self.lang].get(key) or _MESSAGES["en"].get(key, key)
        return text.format(**fields) if fields else text

    def has(self, key: str) -> bool:
        """Whether ``key`` is a message of the tables."""
        return key in _MESSAGES["en"]

    # ------------------------------------------------------------------ numbers and units

    def num(self, value: float | None, digits: int = 3) -> str:
        """``value`` with ``digits`` significant digits in this language (decimal comma in ru/uk)."""
        return format_number(value, digits, self.lang)

    def given(self, value: float | None) -> str:
        """``value`` in its shortest form (``0.01``; ``0,01`` in ru/uk)."""
        return "—" if value is None else localize(f"{value:g}", self.lang)

    def unit(self, unit: str | None) -> str:
        """A unit as this language writes it (:func:`gyroreq.report.unit_text.unit_text`)."""
        return unit_text(unit, self.lang)

    def qty(self, number: str, unit: str | None) -> str:
        """A formatted number and its unit, unbreakable (``0,01 °/ч``)."""
        return quantity(number, unit, self.lang)

    def numbers_in(self, text: str) -> str:
        """Every plain number in ``text`` (a short phrase the program wrote, e.g. ``95 % (1.96σ)``)
        in this language's convention."""
        if self.lang == "en":
            return text
        return _NUMBER_IN_TEXT.sub(lambda m: localize(m.group(0), self.lang), text)

    def quantity_text(self, text: str | None) -> str:
        """``"4.2 arcmin"`` (a number and a unit as one string) → ``4,2′``; else as is."""
        if not text:
            return ""
        number, _, unit = str(text).partition(" ")
        if not re.fullmatch(_SLOTS["num"], number):
            return str(text)
        return quantity(localize(number, self.lang), unit or None, self.lang)

    # ------------------------------------------------------------------ names of values

    def name(self, prefix: str, value: object) -> str:
        """The name of ``value`` of an enumeration (``prefix_value`` in the tables), or the value
        itself when it has none: ``name("objective", "balanced")``."""
        key = f"{prefix}_{value}"
        return self(key) if key in _MESSAGES["en"] else str(value)

    def combine(self, combine: str | None) -> str:
        """``rss`` → ``RSS`` (ru ``СКО``, uk ``СКВ``); ``sum`` → ``SUM`` (ru ``сумма``)."""
        return self.name("combine", combine) if combine else ""

    def level(self, level: object) -> str:
        """A statistical level as a document writes it (``1σ``, ``bound``, ``95 % (1.96σ)``)."""
        if level is None:
            return ""
        text = str(level)
        if text == "bound":
            return self("level_bound")
        if f"published_{text}" in _MESSAGES["en"]:
            return self(f"published_{text}")
        return self.numbers_in(text)

    def scenario(self, name: str) -> str:
        """A scenario's name: the default one (``base``) and the names the program makes of a
        scenario's overrides (``latitude 62 deg, time 10 min``) translated, a user's as given."""
        if name == "base":
            return self("scenario_base")
        if name == "same as the spec":
            return self("scen_same")
        if self.lang == "en":
            return name
        parts = []
        for part in name.split(", "):
            key, _, value = part.partition(" ")
            if f"scen_{key}" not in _MESSAGES["en"] or not value:
                return name  # a user's own name
            if value == "worst":
                shown = self("heading_worst_value")
            elif key == "configuration":
                shown = self(value)
            else:
                shown = self.quantity_text(value)
            parts.append(f"{self(f'scen_{key}')} {shown}")
        return ", ".join(parts)

    def gravity_source(self, source: str) -> str:
        """Where the gravity came from: ``given``, or the normal-gravity formula."""
        return self("gravity_given") if source == "given" else self.text(source)

    def verdict(self, verdict: str | None) -> str:
        """A verdict value (``met``, ``not_met``, ``impossible``, …) in words."""
        return self.name("verdict", verdict) if verdict else ""

    def field(self, field: str) -> str:
        """A spec field a sweep varies, as a reader names it."""
        return self.name("field", field)

    def term_symbol(self, term_id: str, symbol: str) -> str:
        """``gyro Δω``: a term's group and symbol (a sweep's column)."""
        group = term_id.split(".", 1)[0]
        key = f"symbol_{group}"
        return self(key, symbol=symbol) if key in _MESSAGES["en"] else f"{group} {symbol}"

    def technology(self, technology: str | None) -> str:
        """A sensor technology (``FOG`` → ru ``ВОГ``); empty for none."""
        return self.name("tech", technology) if technology else ""

    # ------------------------------------------------------------------ labels from technology

    @staticmethod
    def _techs(technology: Mapping[str, Any] | None) -> tuple[str | None, str | None]:
        tech = technology or {}
        gyro, accel = tech.get("gyro"), tech.get("accel")
        return (gyro if gyro not in (None, "other") else None,
                accel if accel not in (None, "other", "RLG") else None)

    def group_label(self, group: str, technology: Mapping[str, Any] | None = None) -> str:
        """The heading of a sensor group, true to the sensors' technology: the paper's "Laser
        gyros (LG)" / "Accelerometers (AC)" only for RLG gyros; "Gyros (FOG)", "Gyros (MEMS)",
        "Accelerometers (MEMS)" for a stated technology; else "Gyros" / "Accelerometers"."""
        gyro, accel = self._techs(technology)
        if group not in _TECHNOLOGY_GROUPS:  # a group without a sensor technology (the turntable)
            return self(f"group_{group}")
        if gyro == "RLG":
            return self(f"group_{_TECHNOLOGY_GROUPS.get(group, group)}_rlg")
        tech = gyro if group == "gyro" else accel
        word = _TECHNOLOGY_GROUPS.get(group, group)
        if tech:
            return self(f"group_{word}_tech", tech=self.technology(tech))
        return self(f"group_{word}_plain")

    def configuration(self, configuration: str, technology: Mapping[str, Any] | None = None) -> str:
        """The unit's configuration in words: ``three-axis (3 LG + 3 AC)`` for the paper's RLG
        unit, else ``three-axis: three gyros (FOG) + three accelerometers``."""
        gyro, accel = self._techs(technology)
        if gyro == "RLG" or configuration not in ("three-axis", "single-axis"):
            return self(configuration)
        three = configuration == "three-axis"
        gyros = self("three_gyros" if three else "one_gyro")
        accels = self("three_accels" if three else "one_accel")
        if gyro:
            gyros = self("sensors_tech", sensors=gyros, tech=self.technology(gyro))
        if accel:
            accels = self("sensors_tech", sensors=accels, tech=self.technology(accel))
        return self("config_sensors", axes=self("config_three" if three else "config_single"),
                    gyros=gyros, accels=accels)

    # ------------------------------------------------------------------ sentences

    def reason(self, reason: str | None) -> str:
        """A validity reason without its leading "first order does not hold: " (the report's
        sentence says so already), in this language."""
        if not reason:
            return ""
        head = "first order does not hold: "
        if reason.startswith(head):
            return self._parts(reason[len(head):])
        return self.text(reason)

    def text(self, sentence: str | None) -> str:
        """A sentence the program wrote into a document in English (a remark, a warning, a
        reason, a generated name) in this language: recognised by its English wording (the
        ``s_*`` messages), its numbers, units and levels written as this language writes them,
        its term ids in code; several sentences are translated one by one. A sentence that is
        not the program's (a user's note, a datasheet's assumption) is left as written."""
        if not sentence or self.lang == "en":
            return sentence or ""
        return _translate(self.lang, sentence)

    def _parts(self, text: str) -> str:
        return "; ".join(self.text(part) for part in text.split("; "))

    # ------------------------------------------------------------------ the rest

    def procedure(self, proc: dict[str, Any]) -> str:
        """The procedure of an operating-point document (``procedure``) in words: for a turned
        unit also its table, and for a triad its vertical rate (where it is not the default of
        one position, measured)."""
        vertical = proc.get("vertical_rate")
        if proc["turns"] == 0:
            one = self("procedure_one")
            return f"{one}, {self('vertical_known')}" if vertical == "known" else one
        angles = ", ".join(f"{self.given(a)}°" for a in proc["angles_deg"])
        text = self("procedure_many", n=proc["positions"], angles=angles, turns=proc["turns"],
                    index=self.given(proc["index_time_s"]),
                    dwell=localize(f"{proc['dwell_s']:.4g}", self.lang))
        parts = [text, self(f"table_{proc.get('table', 'case')}")]
        if vertical is not None:
            parts.append(self(f"vertical_{vertical}"))
        return ", ".join(parts)

    def fraction_percent(self, fraction: float) -> str:
        """A small probability as a percentage a person can read: 0, "< 0.001" below a
        thousandth of a per cent (smaller figures are the integration's noise, not a
        statistic), else three significant digits."""
        percent = 100.0 * fraction
        if percent == 0.0:
            return "0"
        if percent < 1e-3:
            return "< " + localize("0.001", self.lang)
        return format_number(percent, lang=self.lang)

    def group_names(self, groups: list[str]) -> str:
        """Term groups (``gyro``, ``accel``, …) by their localised names, comma-separated."""
        return ", ".join(self(f"group_{g}") for g in groups)

    def floor(self, info: Mapping[str, Any], tilt_deg: float, *, sentence: bool = False) -> str:
        """Why no alignment time meets the requirement, and what would lift it: a procedures
        row or the ``readiness`` section (``limit_arcmin``, ``floor``, ``mechanism``,
        ``lifts``). ``sentence``: capitalised, with a full stop."""
        limit = localize(f"{info['limit_arcmin']:.3g}", self.lang)
        if info.get("mechanism") == "z_gyro_tilt":
            text = self("floor_z_gyro_tilt", limit=limit, tilt=self.given(tilt_deg))
        else:
            terms = ", ".join(self.term_name(f["id"]) for f in info.get("floor", []))
            text = self("floor_terms", limit=limit, terms=terms or "—")
        for lift in info.get("lifts", []):
            text += "; " + self("floor_lift", setting=f"`{lift['field']}: {lift['value']}`",
                                time=localize(f"{lift['readiness_s']:.4g}", self.lang))
        return f"{text[:1].upper()}{text[1:]}." if sentence else text

    def other_readings(self, shown: list[str]) -> str:
        """The sentence that names the columns of the readings shown beside the judged one
        (``shown``: ``sigma``, ``bound``; their headers ``delta_a_*``), empty for none."""
        columns = [self(f"delta_a_{reading}") for reading in shown]
        if not columns:
            return ""
        if len(columns) == 1:
            return self("other_reading", column=columns[0])
        first, second = columns
        return self("other_readings", column=first, column2=second)

    def term_name(self, term_id: str) -> str:
        """The localised name of a term id such as ``gyro.bias_repeatability`` (an unknown id as is)."""
        key = term_id.split(".", 1)[-1]
        return _TERM_NAMES[self.lang].get(key, term_id)


@lru_cache(maxsize=4096)
def _translate(lang: str, sentence: str) -> str:
    tr = Translator(lang)
    whole = _match(tr, sentence)
    if whole is not None:
        return whole
    pieces = re.split(r"(?<=[.;])\s+(?=[A-Z])", sentence)
    if len(pieces) > 1:
        return " ".join(_match(tr, piece) or piece for piece in pieces)
    return sentence


def _match(tr: Translator, sentence: str) -> str | None:
    for key, pattern in _sentence_patterns():
        found = pattern.fullmatch(sentence)
        if found is not None:
            fields = {name: _field(tr, name, value) for name, value in found.groupdict().items()}
            return tr(key, **fields)
    return None


def _field(tr: Translator, name: str, value: str) -> str:
    """One placeholder's text in ``tr``'s language, by the placeholder's kind."""
    kind = name.rstrip("0123456789")
    if kind == "ids":
        return ", ".join(f"`{i}`" for i in value.split(", "))
    if kind in ("id", "data", "file", "name", "law"):
        return value
    if kind == "num":
        return localize(value, tr.lang)
    if kind == "unit":
        return tr.unit(value)
    if kind == "qty":
        return tr.quantity_text(value)
    if kind == "level":
        return tr.level(value)
    if kind == "kind":
        return tr.name("conv", value)
    if kind == "method":
        return tr.name("method", value)
    if kind == "objective":
        return tr.name("objective", value)
    if kind == "text":
        return tr.text(value) if _match(tr, value) is not None else tr._parts(value)
    translated = tr.text(value)
    return translated if translated != value else tr.numbers_in(value)
