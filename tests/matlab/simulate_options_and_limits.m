function simulate_options_and_limits(scenario)
  % adrcsm_simulate's inputs beyond the plain ones: a 1x1 struct controller (one
  % controller), 'decimate', N against the full trace, the values the MEX API would read as
  % others (sparse, complex, char matrices) refused with the field's name, and a struct or
  % cell nested past the scenario nesting limit refused with its path, Octave still running.
  base = struct('name', 'limits', 'simulation', struct('duration', 0.2, 'sample_time', 1e-3), ...
                'plant', struct('model', 'paper-nominal', 'b', 1.0, 'x0', [0 0.5]), ...
                'reference', struct('signal', 'sine'), 'metrics', struct('steady_window', 0.1));
  ctl = struct('name', 'A', 'c1', 10.0, 'law', struct('type', 'brl', 'epsilon', 30.0, 'a', 0.5), ...
               'observer', struct('type', 'reso', 'omega0', 10.0));

  % One controller as a 1x1 struct: the same run as a cell of one.
  s = base;
  s.controller = ctl;
  one = adrcsm_simulate(s);
  s.controller = {ctl};
  cell_one = adrcsm_simulate(s);
  if !isequal(fieldnames(one), {'A'}) || !one.A.completed || !isequal(one.A.trace, cell_one.A.trace)
    error('a 1x1 struct controller is not the run of a cell of one');
  end
  if one.A.trace.x1(1) != 0 || one.A.trace.x2(1) != 0.5
    error('x0 = [0 0.5] starts at (%g, %g)', one.A.trace.x1(1), one.A.trace.x2(1));
  end
  printf('a 1x1 struct controller: one controller, %d rows\n', rows(one.A.trace.t));

  % Every N-th row from the first, as adrcsm run --decimate N; the metrics are of every sample.
  whole = adrcsm_simulate(scenario);
  names = fieldnames(whole);
  for n = [3 7]
    d = adrcsm_simulate(scenario, 'decimate', n);
    for i = 1:numel(names)
      a = whole.(names{i});
      b = d.(names{i});
      columns = fieldnames(a.trace);
      for k = 1:numel(columns)
        if !isequal(b.trace.(columns{k}), a.trace.(columns{k})(1:n:end))
          error('decimate %d: %s column %s is not every %d-th row', n, names{i}, columns{k}, n);
        end
      end
      if !isequal(b.metrics, a.metrics)
        error('decimate %d: %s metrics differ', n, names{i});
      end
    end
  end
  short = adrcsm_simulate(scenario, {'simulation.duration=1'}, 'decimate', 10);
  if rows(short.(names{1}).trace.t) != 100
    error('duration 1 at decimate 10: %d rows', rows(short.(names{1}).trace.t));
  end
  range = 'is not an integer in [1, 1000000000]';
  expect_error(@() adrcsm_simulate(scenario, 'decimate', 0), ['decimate = 0 ' range]);
  expect_error(@() adrcsm_simulate(scenario, 'decimate', 2.5), ['decimate = 2.5 ' range]);
  expect_error(@() adrcsm_simulate(scenario, 'decimate', 2e9), ['decimate = 2000000000 ' range]);
  expect_error(@() adrcsm_simulate(scenario, 'decimate', [2 3]), ...
               'decimate must be an integer in [1, 1000000000]');
  expect_error(@() adrcsm_simulate(scenario, 'decimate', sparse(3)), ...
               'decimate must be a full array, not sparse');
  expect_error(@() adrcsm_simulate(scenario, 'decimate'), '''decimate'' needs a value (N)');
  expect_error(@() adrcsm_simulate(scenario, 'decimat', 3), ...
               'no option ''decimat''; the options are: decimate');
  printf('decimate 3 and 7: every N-th row of %d traces, the same metrics\n', numel(names));

  % Values the MEX API would read as others.
  s = base;
  s.controller = ctl;
  expect_error(@() adrcsm_simulate(setfield(s, 'plant', setfield(s.plant, 'x0', sparse([0 0.5])))), ...
               'scenario struct: plant.x0 must be a full array, not sparse');
  expect_error(@() adrcsm_simulate(setfield(s, 'plant', setfield(s.plant, 'b', complex(1, 2)))), ...
               'scenario struct: plant.b must be real, not complex');
  expect_error(@() adrcsm_simulate(setfield(s, 'name', ['ab'; 'cd'])), ...
               'scenario struct: name must be a text of one row, not a char array of 2 rows');
  c = ctl;
  c.law.sampled_safe = sparse(true);
  expect_error(@() adrcsm_simulate(setfield(s, 'controller', c)), ...
               'scenario struct: controller(1).law.sampled_safe must be a full array, not sparse');
  expect_error(@() adrcsm_simulate(setfield(s, 'metrics', {complex(1, 1)})), ...
               'scenario struct: metrics{1} must be real, not complex');
  expect_error(@() adrcsm_simulate(s, {['simulation.duration=1'; 'simulation.duration=2']}), ...
               'override 1 (''key=value'') must be a text of one row, not a char array of 2 rows');
  expect_error(@() adrcsm_simulate(s, {3}), 'override 1 (''key=value'') must be a text (a char row)');
  expect_error(@() adrcsm_simulate(['ab'; 'cd']), ...
               'adrcsm_simulate(scenario): the file name must be a text of one row, not a char array of 2 rows');
  printf('sparse, complex and char matrices: refused\n');

  % Nesting: plant is 1 level deep, the struct plant.deep 2, each .x (or cell {1}) one more;
  % past 64 the error names the path, cut in the middle.
  limit = 64;
  nested = [': nested more than 64 levels deep; allowed: at most 64 levels of structs and ' ...
            'arrays (a struct array or cell is one, each of its structs one more)'];
  for depth = [limit, limit + 1, 40000]
    deep = 1;
    for i = 1:depth - 1
      deep = struct('x', deep);
    end
    s.plant.deep = deep;
    if depth <= limit
      % Within the limit: the scenario reader's word on the unknown key.
      got = message_of(@() adrcsm_simulate(s));
      if isempty(strfind(got, 'plant.deep: unknown key'))
        error('depth %d: %s', depth, got);
      end
    else
      expect_error(@() adrcsm_simulate(s), ['scenario struct: ' ...
                   shortened(['plant.deep' repmat('.x', 1, limit - 1)]) nested]);
    end
  end
  deep = 1;
  for i = 1:40000
    deep = {deep};
  end
  s.plant.deep = deep;
  expect_error(@() adrcsm_simulate(s), ['scenario struct: ' ...
               shortened(['plant.deep' repmat('{1}', 1, limit - 1)]) nested]);
  s.plant = rmfield(s.plant, 'deep');
  clear deep;
  again = adrcsm_simulate(s);
  if !isequal(again.A.trace, one.A.trace)
    error('after the nesting errors the run differs');
  end
  printf('structs and cells past %d levels: refused with their path; Octave runs on\n', limit);
end

function got = message_of(f)
  try
    f();
  catch e
    % Octave puts the MEX function's name before its message, MATLAB does not.
    got = regexprep(e.message, '^(adrcsm_simulate: )+', '');
    return;
  end
  error('no error');
end

% A path of more than 125 characters as the errors show it: 60 of each end around " ... ".
function p = shortened(p)
  if numel(p) > 125
    p = [p(1:60) ' ... ' p(end - 59:end)];
  end
end
