function simulate_matches_the_files(scenario, trace_dir)
  % adrcsm_simulate(scenario) against the files `adrcsm run` wrote for it in trace_dir:
  % every trace column bit for bit, the metrics to one unit in the last place (Octave's
  % jsondecode does not round correctly). Then the same scenario as a struct (written here
  % from tests/c_api/nominal.toml) gives the same traces, and an error names the key.
  r = adrcsm_simulate(scenario);
  info = jsondecode(fileread(fullfile(trace_dir, 'metrics.json')));
  cs = info.controllers;
  if !iscell(cs), cs = num2cell(cs); end
  names = fieldnames(r);
  if numel(names) != numel(cs), error('%d controllers, metrics.json has %d', numel(names), numel(cs)); end
  for i = 1:numel(cs)
    c = r.(names{i});
    if !strcmp(c.name, cs{i}.name) || !c.completed
      error('controller %d: %s, completed %d', i, c.name, c.completed);
    end
    file = fullfile(trace_dir, ['trace-' c.name '.csv']);
    header = strsplit(strtrim(fgetl(fopen(file))), ',');
    values = dlmread(file, ',', 1, 0);
    for k = 1:numel(header)
      a = c.trace.(header{k});
      if any(typecast(a, 'uint64') != typecast(values(:, k), 'uint64'))
        error('%s: trace column %s differs from %s', c.name, header{k}, file);
      end
    end
    fields = fieldnames(cs{i}.metrics);
    for f = 1:numel(fields)
      j = cs{i}.metrics.(fields{f});
      v = c.metrics.(fields{f});
      if (isempty(j) && !isnan(v)) || (!isempty(j) && abs(v - j) > eps(j))
        error('%s: metrics.%s = %.17g, metrics.json %.17g', c.name, fields{f}, v, j);
      end
    end
    printf('%s: %d columns of %d rows and %d metrics equal the files\n', c.name, ...
           numel(header), rows(values), numel(fields));
  end
  s = struct('name', 'c-api-nominal', ...
             'simulation', struct('duration', 2.0, 'sample_time', 0.001), ...
             'plant', struct('model', 'paper-nominal', 'b', 1.0, 'x0', [0.2 -0.1]), ...
             'reference', struct('signal', 'sine'), 'metrics', struct('steady_window', 1.0));
  s.controller = struct( ...
    'name', {'BRL-RESO', 'BRL-SAFE-USDE-ZOH', 'CRL-LESO', 'BRL-SLOPE', 'BRL-LAYER', ...
             'BRL-KAPPA', 'PRL-IMPLICIT'}, ...
    'c1', {10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0}, ...
    'u_max', {inf, 8.0, inf, inf, inf, inf, inf}, 'b0', {1.0, 1.0, 1.2, 1.0, 1.0, 1.0, 1.0}, ...
    'law', {struct('type', 'brl', 'epsilon', 30.0, 'a', 0.5), ...
            struct('type', 'brl', 'epsilon', 30.0, 'a', 0.5, 'sampled_safe', true), ...
            struct('type', 'crl', 'epsilon', 20.0), ...
            struct('type', 'brl', 'epsilon', 30.0, 'a', 0.5, 'sampled_safe', true, ...
                   'kappa', 40.0, 'layer', 0.01), ...
            struct('type', 'brl', 'epsilon', 30.0, 'a', 0.5, 'sampled_safe', true, ...
                   'layer', 0.01), ...
            struct('type', 'brl', 'epsilon', 30.0, 'a', 0.5, 'sampled_safe', true, ...
                   'kappa', 40.0), ...
            struct('type', 'prl', 'epsilon', 30.0, 'alpha', 0.5, ...
                   'discretization', 'implicit')}, ...
    'observer', {struct('type', 'reso', 'omega0', 10.0), ...
                 struct('type', 'usde', 'k', 0.05, 'method', 'zoh'), ...
                 struct('type', 'leso', 'omega0', 30.0), struct('type', 'reso', 'omega0', 10.0), ...
                 struct('type', 'reso', 'omega0', 10.0), struct('type', 'reso', 'omega0', 10.0), ...
                 struct('type', 'reso', 'omega0', 10.0)});
  q = adrcsm_simulate(s);
  for i = 1:numel(names)
    if !isequal(q.(names{i}).trace, r.(names{i}).trace)
      error('%s: the struct scenario gives another trace than the file', names{i});
    end
  end
  printf('the struct scenario: the same %d traces\n', numel(names));
  s.simulation.sampel_time = 1e-3;
  try
    adrcsm_simulate(s);
    error('a misspelt key was accepted');
  catch e
    if isempty(strfind(e.message, 'sampel_time'))
      error('the error does not name the key: %s', e.message);
    end
  end
  % A plant written from its physical parameters: an override of K reaches b = K / J (the
  % command's integral scales as 1 / b), and an override of a parameter no expression uses
  % is refused with the command's words.
  m = struct('name', 'motor', 'simulation', struct('duration', 1.0, 'sample_time', 0.001), ...
             'plant', struct('model', 'expression', 'b', 'K / J', 'h', '-(B / J) * x2', ...
                             'parameters', struct('J', 0.01, 'B', 0.1, 'K', 0.5)), ...
             'reference', struct('signal', 'step'), 'metrics', struct('steady_window', 0.5));
  m.controller = {struct('name', 'BRL', 'c1', 10.0, 'b0', 50.0, ...
                        'law', struct('type', 'brl', 'epsilon', 30.0, 'a', 0.5), ...
                        'observer', struct('type', 'reso', 'omega0', 20.0))};
  lo = adrcsm_simulate(m, {'plant.parameters.K=0.35'});
  hi = adrcsm_simulate(m, {'plant.parameters.K=0.65'});
  if !(lo.BRL.metrics.iau > hi.BRL.metrics.iau)
    error('K = 0.35 gives iau %.17g, K = 0.65 %.17g: the override did not reach b', ...
          lo.BRL.metrics.iau, hi.BRL.metrics.iau);
  end
  printf('motor: iau %.6g at K = 0.35, %.6g at K = 0.65\n', lo.BRL.metrics.iau, hi.BRL.metrics.iau);
  try
    adrcsm_simulate(m, {'plant.parameters.L=1'});
    error('an unused parameter was accepted');
  catch e
    if isempty(strfind(e.message, 'plant.parameters.L: not used by any expression of the plant (used: B, J, K)'))
      error('the error does not name the unused parameter: %s', e.message);
    end
  end
end
